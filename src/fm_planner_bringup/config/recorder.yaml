# Parameters of fm_planner_bringup/recorder and fm_planner_bringup/replayer (defaults, as in
# the code).  ros2 run fm_planner_bringup recorder --ros-args --params-file config/recorder.yaml
# String lists that are empty by default (recorder: topics; replayer: topics, remap,
# wait_for_subscribers) are left out: an empty YAML list carries no type for rcl.
recorder:
  ros__parameters:
    output: ""              # .mcap path; "" -> <directory>/run_YYYYMMDD_HHMMSS/run_YYYYMMDD_HHMMSS.mcap
    directory: "."          # where automatic names go (one rosbag2 bag directory per run)
    topic_regex: ""         # with topics: what to record; both empty -> every topic
    exclude_regex: ""       # never record these (re.search)
    include_hidden: false
    compression: zstd       # zstd | none (per chunk)
    chunk_size: 1048576     # [bytes] a SIGKILL loses at most the open chunk
    flush_period: 1.0       # [s] ...or at most this much
    discovery_period: 0.5   # [s] graph poll for topics that appear later
    queue_depth: 100        # [messages] keep-last depth of the raw subscriptions
    metadata_yaml: true     # rosbag2 metadata.yaml beside the .mcap

replayer:
  ros__parameters:
    bag: ""                 # .mcap file or bag directory (required)
    rate: 1.0               # playback speed factor
    topic_regex: ""
    exclude_regex: ""
    clock: false            # publish /clock from log_time (use_sim_time consumers)
    clock_frequency: 100.0  # [Hz] /clock ticks between messages
    wait_timeout: 10.0      # [s] for wait_for_subscribers
    start_delay: 0.0        # [s]
    linger: 1.0             # [s] stay up after the last message (latched topics); < 0: forever
    qos_depth: 100          # [messages] volatile topics
    latched_depth: 1        # [messages] transient-local topics
