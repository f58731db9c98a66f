# Defaults of the planner server (fm_planner_server/planner). The values are the
# schemas' defaults (fm_planner_core.server.SERVER_PARAMS and each backend's
# param_schema); test_planner_yaml.py fails when they disagree.
#   ros2 run fm_planner_server planner --ros-args --params-file config/planner.yaml
/**:
  ros__parameters:
    default_planner: astar          # used when PlanPath.planner_id is empty, and for goal_pose
    fallback_planner: ""            # tried when the chosen backend fails ("" = none)
    planners: [astar, rrt, greedy, visibility]   # enabled backend ids
    clearance: 0.7                  # [m] box surface -> vehicle centre (0.2 m radius + 0.5 m margin)
    clearance_mode: surface         # surface | center (paper: 1.2 m from obstacle centres)
    interpolation_step: 0.5         # [m] spacing of the refined path (paper: 0.5)
    timeout: 10.0                   # [s] per request (the fallback gets its own)
    bounds:
      x: [-3.0, 3.0]                # [m] paper workspace
      y: [-8.0, 8.0]
      z: [0.0, 3.0]
    bounds_clearance: 0.2           # [m] body radius: the centre keeps this far inside floor, ceiling, walls
    frame_id: map                   # read-only; requests/obstacles must be in it (or empty)
    replan_on_obstacles: true       # replan the goal_pose goal when new obstacles block the path
    replan_min_interval: 1.0        # [s] at most one replan per interval
    retry_backoff_max: 16.0         # [s] a failing plan: retries 1, 2, 4, ... s apart, at most this
    goal_tolerance: 0.3             # [m] goal reached: stop replanning
    plan_at_goal_altitude: true     # goal_pose: plan at the goal altitude (paper: fixed altitude)
    replan_tolerance: 0.1           # [m] replan only when the path passes closer than clearance - this
    min_replan_clearance: 0.35      # [m] a vehicle already inside a late obstacle's margin replans with what it has
    replan_on_hold_after: 1.0       # [s] the executor holds (safety stop, path rejected) this long: replan
    escape_distance: 2.0            # [m] ... but first backs out (at most this far) to full clearance
    preload_backends: true          # load default + fallback backends (models) at start-up

    # Per-backend parameters <planner_id>.<name> (each backend's param_schema; every
    # backend also takes <planner_id>.delay [s], injected latency, default 0).
    astar:
      cells: 50                     # paper: 50 x 50 grid (0.12 m x 0.32 m cells)
      cell_size: 0.0                # [m] square cells instead; 0 = use cells
      connectivity: 4               # 4 (paper) or 8
    greedy:
      cells: 50
      cell_size: 0.0
      max_steps: 500                # K_max (paper)
      seed: 0
    rrt:
      step: 0.12                    # [m] delta = one paper cell
      goal_tolerance: 0.24          # [m] epsilon = two cells
      max_iterations: 20000
      seed: 0
      goal_bias: 0.0
    visibility:
      arc_segments: 1               # octagons
      max_arc_segments: 8           # refine x2 up to this when no path is found (narrow gaps)
    llm_local:
      model_path: ""                # "" = shipped small planner model (models/fmp-planner-small)
      adapter_path: ""              # PEFT LoRA adapter ("" = none)
      samples: 4                    # self-consistency: n answers, shortest valid wins
      temperature: 0.7              # answers 2..n (answer 1 is greedy)
      max_new_tokens: 0             # 0 = 36 (dialect) / 512 (chat models)
      device: cpu                   # cpu | cuda | auto
      seed: 0
      threads: 1                    # torch CPU threads (0 = torch default: one per core;
                                    # on a loaded machine that made queries 15-50x slower)
      decoding: collision           # the mask (fm_planner_llm.constrained): syntax = grammar only |
                                    # collision = free unvisited corners, the model routes |
                                    # guided = + shortest-path progress, the mask routes
      critique_rounds: 2            # critique and revise: a colliding answer's first violation
                                    # goes back to the model (models trained on it), <= N rounds
      engine: auto                  # auto = lean KV-cache decoder for a plain Llama (same
                                    # answers, faster) | transformers
    llm_openai:                     # any OpenAI-compatible server (config/endpoints.yaml)
      endpoint: llamacpp-fmp-small  # preset name; e.g. nim-llama-3.1-8b (NVIDIA_API_KEY)
      samples: 1
      decoding: collision           # as llm_local's, sent as a llama.cpp grammar
      critique_rounds: 2            # colliding answers: the checker's critique as a follow-up
                                    # user message, the model answers again, <= N rounds
      require_grammar: false        # true: fail when the server rejects the grammar
                                    # (false: unconstrained answers, decoding "none")
      record_path: ""               # JSONL record of every call ("" = off)
      replay_path: ""               # answer offline from such a record
    corner_random:                  # model-free baseline: uniform choice under the mask
      decoding: collision
      seed: 0
      samples: 4
    corner_argmin:                  # model-free baseline: least segment + exact cost-to-go
      decoding: collision
      seed: 0
      samples: 4
    vlm_openai:                     # bird's-eye map image + prompt (paper's VLM planner)
      endpoint: openai-gpt-4o
      few_shot: 3
      step: 0.1                     # [m] paper: 0.1 m interpolation for VLM paths
