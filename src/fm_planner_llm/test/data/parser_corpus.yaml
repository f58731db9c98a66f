# Model answers the parser must survive, with the expected result.
# expect: {waypoints: [[x, y, z], ...]} (exact, 1e-9), or {n: <count>} for shape only,
#         or {vertex_ids: [[i, j], ...]} for the small-model dialect (decoded on `problem`),
#         or {error: <ParseErrorKind>}.
# problem: a shipped scenario name the parser may use (altitude, dialect decoding).
- name: plain json object
  text: '{"waypoints": [[0.0, 6.0, 0.5], [1.6, -1.5, 0.5], [0.0, -7.0, 0.5]]}'
  expect: {waypoints: [[0.0, 6.0, 0.5], [1.6, -1.5, 0.5], [0.0, -7.0, 0.5]]}
- name: bare list of points
  text: '[[0, 6, 0.5], [1.5, 0, 0.5], [0, -7, 0.5]]'
  expect: {waypoints: [[0.0, 6.0, 0.5], [1.5, 0.0, 0.5], [0.0, -7.0, 0.5]]}
- name: json code fence with chatter
  text: |
    Sure! Here is a collision-free path:
    ```json
    {"waypoints": [[0.0, 6.0, 0.5], [-1.4, -3.5, 0.5], [0.0, -7.0, 0.5]]}
    ```
    Let me know if you need anything else.
  expect: {waypoints: [[0.0, 6.0, 0.5], [-1.4, -3.5, 0.5], [0.0, -7.0, 0.5]]}
- name: fence without language
  text: "```\n[[1, 2, 3], [4, 5, 6]]\n```"
  expect: {waypoints: [[1.0, 2.0, 3.0], [4.0, 5.0, 6.0]]}
- name: think block then json
  text: |
    <think>The obstacle at (0, -1.5) blocks the line, so I go around it on the right. Maybe [[9, 9, 9]]? No.</think>
    {"waypoints": [[0, 6, 0.5], [1.3, -1.5, 0.5], [0, -7, 0.5]]}
  expect: {waypoints: [[0.0, 6.0, 0.5], [1.3, -1.5, 0.5], [0.0, -7.0, 0.5]]}
- name: unclosed think block
  text: "<think>First I compute the distance from the start to the first obstacle, which is"
  expect: {error: TRUNCATED}
- name: only a think block
  text: "<think>hmm</think>   "
  expect: {error: EMPTY}
- name: empty string
  text: ''
  expect: {error: EMPTY}
- name: whitespace only
  text: "   \n\t  "
  expect: {error: EMPTY}
- name: tuples in prose
  text: "Fly from (0, 6, 0.5) to (1.5, -1.5, 0.5), then to (0, -7, 0.5)."
  expect: {waypoints: [[0.0, 6.0, 0.5], [1.5, -1.5, 0.5], [0.0, -7.0, 0.5]]}
- name: bracket points in prose
  text: "Waypoints: start [0.0, 6.0, 0.5], then [2.0, 0.0, 0.5], finally [0.0, -7.0, 0.5]."
  expect: {waypoints: [[0.0, 6.0, 0.5], [2.0, 0.0, 0.5], [0.0, -7.0, 0.5]]}
- name: 2d tuples get the start altitude
  problem: s1
  text: "Path: (0, 6) -> (1.5, -1.5) -> (0, -7)"
  expect: {waypoints: [[0.0, 6.0, 0.5], [1.5, -1.5, 0.5], [0.0, -7.0, 0.5]]}
- name: 2d json points get the start altitude
  problem: s1
  text: '{"waypoints": [[0, 6], [0, -7]]}'
  expect: {waypoints: [[0.0, 6.0, 0.5], [0.0, -7.0, 0.5]]}
- name: trailing chatter after json
  text: '{"waypoints": [[0, 6, 0.5], [0, -7, 0.5]]} I hope this path [is] fine {really}.'
  expect: {waypoints: [[0.0, 6.0, 0.5], [0.0, -7.0, 0.5]]}
- name: leading chatter with braces
  text: 'Consider {the obstacles}. Answer: {"waypoints": [[0, 6, 0.5], [0, -7, 0.5]]}'
  expect: {waypoints: [[0.0, 6.0, 0.5], [0.0, -7.0, 0.5]]}
- name: truncated json
  text: '{"waypoints": [[0.0, 6.0, 0.5], [1.6, -1.5, 0.5], [0.0, -7'
  expect: {error: TRUNCATED}
- name: truncated in fence
  text: "```json\n{\"waypoints\": [[0.0, 6.0, 0.5], [1.6,"
  expect: {error: TRUNCATED}
- name: nan coordinate
  text: '{"waypoints": [[0.0, 6.0, 0.5], [NaN, -1.5, 0.5], [0.0, -7.0, 0.5]]}'
  expect: {error: NON_FINITE}
- name: infinity coordinate
  text: '{"waypoints": [[0.0, 6.0, 0.5], [Infinity, -1.5, 0.5]]}'
  expect: {error: NON_FINITE}
- name: negative infinity string
  text: '{"waypoints": [[0.0, 6.0, 0.5], ["-inf", -1.5, 0.5]]}'
  expect: {error: NON_FINITE}
- name: nan in prose tuple
  text: "go to (nan, 1, 0.5) then (0, -7, 0.5)"
  expect: {error: NON_FINITE}
- name: wrong arity four
  text: '{"waypoints": [[0.0, 6.0, 0.5, 1.0], [0.0, -7.0, 0.5, 1.0]]}'
  expect: {error: WRONG_ARITY}
- name: wrong arity one
  text: '{"waypoints": [[0.0], [1.0]]}'
  expect: {error: WRONG_ARITY}
- name: absurd magnitude
  text: '{"waypoints": [[0.0, 6.0, 0.5], [1e9, -1.5, 0.5], [0.0, -7.0, 0.5]]}'
  expect: {error: OUT_OF_RANGE}
- name: absurd negative magnitude in prose
  text: "(0, 6, 0.5), (-123456.0, 2, 0.5), (0, -7, 0.5)"
  expect: {error: OUT_OF_RANGE}
- name: empty waypoint list
  text: '{"waypoints": []}'
  expect: {error: NO_WAYPOINTS}
- name: refusal
  text: "I'm sorry, but I cannot help with planning drone flights."
  expect: {error: NO_WAYPOINTS}
- name: json without points
  text: '{"answer": "go around the obstacles on the left"}'
  expect: {error: NO_WAYPOINTS}
- name: point objects
  text: '{"path": [{"x": 0, "y": 6, "z": 0.5}, {"x": 1.5, "y": 0, "z": 0.5}, {"x": 0, "y": -7, "z": 0.5}]}'
  expect: {waypoints: [[0.0, 6.0, 0.5], [1.5, 0.0, 0.5], [0.0, -7.0, 0.5]]}
- name: nested answer object
  text: '{"result": {"waypoints": [[0, 6, 0.5], [0, -7, 0.5]]}, "note": "ok"}'
  expect: {waypoints: [[0.0, 6.0, 0.5], [0.0, -7.0, 0.5]]}
- name: uppercase key
  text: '{"Waypoints": [[0, 6, 0.5], [0, -7, 0.5]]}'
  expect: {waypoints: [[0.0, 6.0, 0.5], [0.0, -7.0, 0.5]]}
- name: numeric strings
  text: '{"waypoints": [["0", "6", "0.5"], ["0", "-7", "0.5"]]}'
  expect: {waypoints: [[0.0, 6.0, 0.5], [0.0, -7.0, 0.5]]}
- name: single quotes python style
  text: "{'waypoints': [(0, 6, 0.5), (1.5, 0, 0.5), (0, -7, 0.5)]}"
  expect: {waypoints: [[0.0, 6.0, 0.5], [1.5, 0.0, 0.5], [0.0, -7.0, 0.5]]}
- name: trailing comma
  text: '{"waypoints": [[0, 6, 0.5], [0, -7, 0.5],]}'
  expect: {waypoints: [[0.0, 6.0, 0.5], [0.0, -7.0, 0.5]]}
- name: scientific notation
  text: '[[0e0, 6.0e0, 5e-1], [0, -7.0, 0.5]]'
  expect: {waypoints: [[0.0, 6.0, 0.5], [0.0, -7.0, 0.5]]}
- name: two json blocks takes the first with points
  text: 'Draft: {"note": 1}. Final: {"waypoints": [[0, 6, 0.5], [0, -7, 0.5]]} and {"waypoints": [[9, 9, 9]]}'
  expect: {waypoints: [[0.0, 6.0, 0.5], [0.0, -7.0, 0.5]]}
- name: booleans are not coordinates
  text: '{"waypoints": [[true, false, 0.5]]}'
  expect: {error: NO_WAYPOINTS}
- name: not a string
  text: null
  expect: {error: EMPTY}
- name: dialect straight line
  problem: s1
  text: "W G"
  expect: {vertex_ids: []}
- name: dialect two corners
  problem: s1
  text: "W o0 v1 o1 v2 G"
  expect: {vertex_ids: [[0, 1], [1, 2]]}
- name: dialect with eos text and spaces
  problem: s1
  text: "  W o0 v6   o0 v5 G </s>"
  expect: {vertex_ids: [[0, 6], [0, 5]]}
- name: dialect obstacle index out of range
  problem: s1
  text: "W o5 v1 G"
  expect: {error: BAD_INDEX}
- name: dialect vertex index out of range
  problem: s1
  text: "W o0 v9 G"
  expect: {error: BAD_INDEX}
- name: dialect truncated before G
  problem: s1
  text: "W o0 v1 o1"
  expect: {error: TRUNCATED}
- name: dialect missing vertex
  problem: s1
  text: "W o0 o1 v2 G"
  expect: {error: BAD_TOKEN}
- name: dialect garbage word
  problem: s1
  text: "W o0 v1 banana G"
  expect: {error: BAD_TOKEN}
- name: dialect on a flipped problem (goal north of start)
  problem: t1
  text: "W o0 v3 o0 v2 o3 v1 G"
  expect: {vertex_ids: [[0, 3], [0, 2], [3, 1]]}
- name: dialect without a problem is prose
  text: "W o0 v1 G"
  expect: {error: NO_WAYPOINTS}
