# OpenAI-compatible endpoints for the llm_openai / vlm_openai planners.
#
# Every field is documented in fm_planner_llm/endpoints.py (EndpointConfig).
# API keys are never written here: api_key_env names the environment variable.
# Select one with the planner parameter `endpoint: <name>`; list them with
#   python -m fm_planner_llm.bench_endpoints --list
#
# The eight hosted models are the ones the paper benchmarked through NVIDIA NIM
# (Table 1). The paper's VLMs (GPT-4o, Gemini 2, Copilot, Claude 3.5, Grok 3) were
# used through their chat UIs; `openai-gpt-4o` is the one of them with an
# OpenAI-compatible API, and any vision model on a local server works too.

defaults:
  timeout: 60.0          # one HTTP attempt [s]; the planner deadline caps the total
  connect_timeout: 5.0   # [s]
  max_tokens: 512
  temperature: 0.2
  max_retries: 3         # on 429 / 5xx / connection errors, honouring Retry-After
  backoff_initial: 0.5   # [s], doubled per retry, jittered
  backoff_max: 8.0       # [s]
  max_concurrency: 4     # requests in flight per endpoint and process

endpoints:
  # --- NVIDIA NIM (https://build.nvidia.com), key in NVIDIA_API_KEY ------------
  nim-llama-3.1-8b:
    base_url: https://integrate.api.nvidia.com/v1
    model: meta/llama-3.1-8b-instruct
    api_key_env: NVIDIA_API_KEY
    key_required: true
    description: "Llama-3.1-8B-Instruct (the paper's best LLM)"
  nim-qwen2.5-coder-7b:
    base_url: https://integrate.api.nvidia.com/v1
    model: qwen/qwen2.5-coder-7b-instruct
    api_key_env: NVIDIA_API_KEY
    key_required: true
    description: "Qwen-2.5-coder-7B-Instruct"
  nim-qwen2.5-coder-32b:
    base_url: https://integrate.api.nvidia.com/v1
    model: qwen/qwen2.5-coder-32b-instruct
    api_key_env: NVIDIA_API_KEY
    key_required: true
    description: "Qwen-2.5-coder-32B-Instruct"
  nim-gemma-2-9b:
    base_url: https://integrate.api.nvidia.com/v1
    model: google/gemma-2-9b-it
    api_key_env: NVIDIA_API_KEY
    key_required: true
    description: "Gemma-2-9B-it"
  nim-gemma-2-27b:
    base_url: https://integrate.api.nvidia.com/v1
    model: google/gemma-2-27b-it
    api_key_env: NVIDIA_API_KEY
    key_required: true
    description: "Gemma-2-27B-it"
  nim-mistral-nemo-12b:
    base_url: https://integrate.api.nvidia.com/v1
    model: nv-mistralai/mistral-nemo-12b-instruct
    api_key_env: NVIDIA_API_KEY
    key_required: true
    description: "Mistral-nemo-12B-Instruct"
  nim-mistral-small-24b:
    base_url: https://integrate.api.nvidia.com/v1
    model: mistralai/mistral-small-24b-instruct
    api_key_env: NVIDIA_API_KEY
    key_required: true
    description: "Mistral-small-24B-Instruct"
  nim-deepseek-r1:
    base_url: https://integrate.api.nvidia.com/v1
    model: deepseek-ai/deepseek-r1
    api_key_env: NVIDIA_API_KEY
    key_required: true
    # R1 thinks out loud (<think>...</think>) before answering: more tokens and time.
    max_tokens: 4096
    temperature: 0.6
    timeout: 180.0
    description: "DeepSeek-R1 (reasoning model)"

  # --- Hosted VLM ------------------------------------------------------------
  openai-gpt-4o:
    base_url: https://api.openai.com/v1
    model: gpt-4o
    api_key_env: OPENAI_API_KEY
    key_required: true
    vision: true
    description: "GPT-4o (one of the paper's VLMs)"

  # --- Hugging Face Inference Endpoint (the paper's on-drone setup served the
  #     fine-tuned Llama-3.1-8B from Hugging Face); set base_url to your endpoint.
  hf-endpoint-llama-3.1-8b:
    base_url: https://YOUR-ENDPOINT.endpoints.huggingface.cloud/v1
    model: tgi
    api_key_env: HF_TOKEN
    key_required: true
    description: "Hugging Face Inference Endpoint (TGI, OpenAI route)"
  hf-router-llama-3.1-8b:
    base_url: https://router.huggingface.co/v1
    model: meta-llama/Llama-3.1-8B-Instruct
    api_key_env: HF_TOKEN
    key_required: true
    description: "Hugging Face inference router"

  # --- Local servers (no key needed) -----------------------------------------
  # llama.cpp server with the shipped small planner model converted to GGUF:
  #   fmp-gguf-export --out fmp-planner-small.gguf
  #   python -m llama_cpp.server --model fmp-planner-small.gguf --host 127.0.0.1 --port 8080
  llamacpp-fmp-small:
    base_url: http://127.0.0.1:8080/v1
    model: fmp-planner-small
    api: completions
    prompt_format: fmp
    temperature: 0.0
    max_tokens: 40          # W + 16 corner pairs + G (the model card: context 128)
    timeout: 20.0
    # llama-cpp-python penalizes repeated tokens by default (1.1): the dialect repeats
    # obstacle indices by design, and llm_local decodes without a penalty.
    extra_body: {repeat_penalty: 1.0}
    description: "shipped small planner model, GGUF, llama.cpp server (local)"
  # llama.cpp server with any instruct GGUF (e.g. Llama-3.1-8B-Instruct Q4_K_M)
  llamacpp-chat:
    base_url: http://127.0.0.1:8080/v1
    model: local
    response_format: json_object
    extra_body: {repeat_penalty: 1.0}
    description: "llama.cpp server, chat model (local)"
  vllm-llama-3.1-8b:
    base_url: http://127.0.0.1:8000/v1
    model: meta-llama/Llama-3.1-8B-Instruct
    api_key_env: VLLM_API_KEY
    response_format: json_schema
    description: "vLLM OpenAI server (local)"
  ollama-llama3.1-8b:
    base_url: http://localhost:11434/v1
    model: llama3.1:8b
    response_format: json_object
    description: "Ollama (local)"
  ollama-llava:
    base_url: http://localhost:11434/v1
    model: llava:13b
    vision: true
    description: "Ollama vision model (local)"
