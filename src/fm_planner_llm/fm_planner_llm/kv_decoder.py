"""A lean incremental decoder for small Llama-architecture models (torch only).

Why: the shipped planner model has 2 M parameters; one decoding step of its 4-answer
batch is about 0.1 ms of matrix products, and ``transformers``' general forward (cache
objects, mask construction, output records, kernel hooks) costs several times that in
Python per step. The dialect backend (:mod:`fm_planner_llm.backends.local`) decodes
step by step under a mask, so that overhead was most of a plan's latency.

:class:`KVDecoder` computes the same function as ``LlamaForCausalLM.forward`` (RMSNorm,
rotary attention with a key/value cache, SiLU-gated MLP, tied or separate output head)
from the model's own weight tensors (shared, not copied), for the plain architecture
only; :func:`unsupported_reason` says why a model is not plain (then the backend keeps
``transformers``). Tests compare its logits and answers with ``transformers``'.
"""

from __future__ import annotations

import math
from dataclasses import dataclass


def head_dim(config) -> int:
    """Per-head size of a Llama ``config``: its own ``head_dim``, else hidden size / query
    heads (also used by ``train.grow``, which keeps it)."""
    return int(getattr(config, 'head_dim', None)
               or config.hidden_size // config.num_attention_heads)


def unsupported_reason(model) -> str | None:
    """Why ``model`` cannot run on :class:`KVDecoder` (None: it can).

    Plain means: a ``LlamaForCausalLM`` without adapters, ``silu`` MLP without biases,
    attention without biases, as many key/value heads as query heads, default rotary
    embedding (no scaling).
    """
    if type(model).__name__ != 'LlamaForCausalLM':
        return f'{type(model).__name__} is not a plain LlamaForCausalLM'
    c = model.config
    hd = head_dim(c)
    rope = getattr(c, 'rope_parameters', None) or getattr(c, 'rope_scaling', None) or {}
    checks = (
        (getattr(c, 'hidden_act', '') == 'silu', f"hidden_act {c.hidden_act!r}"),
        (not getattr(c, 'attention_bias', False), 'attention bias'),
        (not getattr(c, 'mlp_bias', False), 'MLP bias'),
        (c.num_key_value_heads == c.num_attention_heads, 'grouped-query attention'),
        (rope.get('rope_type', 'default') == 'default', f"rope_type {rope.get('rope_type')}"),
        (getattr(c, 'pretraining_tp', 1) == 1, 'pretraining_tp'),
        (math.isclose(getattr(model.model.layers[0].self_attn, 'scaling', hd ** -0.5),
                      hd ** -0.5), 'attention scaling other than 1/sqrt(head_dim)'),
    )
    for ok, what in checks:
        if not ok:
            return f'{what} is not supported by the lean decoder'
    return None


class KVDecoder:
    """Batched incremental decoding with a preallocated key/value cache.

    Usage: ``cache, logits = dec.start(prompt_ids, n)`` (the prompt once, its cache
    copied to ``n`` rows), then ``logits = dec.step(cache, tokens)`` with one token per
    row. Logits are float32 ``[n, vocab]``. ``max_len`` bounds prompt + generated tokens
    (the model's context by default). The decoder holds only the (read-only) weights;
    each answer batch has its own :class:`KVCache`, so queries may run concurrently.
    """

    def __init__(self, model, max_len: int = 0):
        import torch
        reason = unsupported_reason(model)
        if reason:
            raise ValueError(reason)
        self.torch = torch
        c = model.config
        self.heads = int(c.num_attention_heads)
        self.head_dim = head_dim(c)
        self.eps = float(c.rms_norm_eps)
        self.max_len = int(max_len or c.max_position_embeddings)
        base = model.model
        self.embed = base.embed_tokens.weight
        self.layers = []
        for layer in base.layers:
            a, m = layer.self_attn, layer.mlp
            self.layers.append((layer.input_layernorm.weight,
                                # q, k, v in one product: [3 * heads * head_dim, hidden]
                                torch.cat([a.q_proj.weight, a.k_proj.weight,
                                           a.v_proj.weight], 0),
                                a.o_proj.weight, layer.post_attention_layernorm.weight,
                                torch.cat([m.gate_proj.weight, m.up_proj.weight], 0),
                                m.down_proj.weight))
        self.norm = base.norm.weight
        self.head = model.lm_head.weight
        theta = float((getattr(c, 'rope_parameters', None) or {}).get(
            'rope_theta', getattr(c, 'rope_theta', 10000.0)))
        device = self.embed.device
        inv = 1.0 / theta ** (torch.arange(0, self.head_dim, 2, dtype=torch.float32,
                                           device=device) / self.head_dim)
        ang = torch.outer(torch.arange(self.max_len, dtype=torch.float32, device=device), inv)
        ang = torch.cat([ang, ang], -1)                      # [max_len, head_dim]
        self.cos, self.sin = ang.cos().to(self.embed.dtype), ang.sin().to(self.embed.dtype)

    # -- the model ------------------------------------------------------------------------
    def _rms(self, x, w):
        return x * self.torch.rsqrt(x.pow(2).mean(-1, keepdim=True) + self.eps) * w

    def _rope(self, x, cos, sin):
        h = self.head_dim // 2
        rot = self.torch.cat([-x[..., h:], x[..., :h]], -1)
        return x * cos + rot * sin

    def _forward(self, cache: 'KVCache', ids, start: int):
        """Logits of the last position of ``ids`` [rows, T] at positions start..start+T-1,
        writing their keys and values into ``cache``."""
        torch = self.torch
        F = torch.nn.functional
        rows, T = ids.shape
        end = start + T
        if end > self.max_len:
            raise ValueError(f'{end} tokens exceed the decoder context of {self.max_len}')
        x = F.embedding(ids, self.embed)
        cos, sin = self.cos[start:end], self.sin[start:end]
        hd, nh = self.head_dim, self.heads
        for i, (w_in, w_qkv, w_o, w_post, w_gu, w_down) in enumerate(self.layers):
            h = self._rms(x, w_in)
            qkv = F.linear(h, w_qkv).view(rows, T, 3, nh, hd).permute(2, 0, 3, 1, 4)
            q = self._rope(qkv[0], cos, sin)
            cache.k[i, :, :, start:end] = self._rope(qkv[1], cos, sin)
            cache.v[i, :, :, start:end] = qkv[2]
            a = F.scaled_dot_product_attention(q, cache.k[i, :, :, :end], cache.v[i, :, :, :end],
                                               is_causal=T > 1 and start == 0)
            x = x + F.linear(a.transpose(1, 2).reshape(rows, T, nh * hd), w_o)
            g, u = F.linear(self._rms(x, w_post), w_gu).chunk(2, -1)
            x = x + F.linear(F.silu(g) * u, w_down)
        return F.linear(self._rms(x[:, -1], self.norm), self.head)

    # -- decoding ------------------------------------------------------------------------
    def start(self, prompt_ids: list[int], rows: int) -> tuple['KVCache', object]:
        """Run the prompt once and give each of ``rows`` answers a copy of its cache;
        the cache and the next token's logits, ``[rows, vocab]``."""
        torch = self.torch
        if not prompt_ids:
            raise ValueError('empty prompt')
        shape = (len(self.layers), 1, self.heads, self.max_len, self.head_dim)
        k = torch.zeros(shape, dtype=self.embed.dtype, device=self.embed.device)
        cache = KVCache(k, torch.zeros_like(k), 0)
        with torch.no_grad():
            ids = torch.tensor([prompt_ids], device=self.embed.device)
            logits = self._forward(cache, ids, 0)
        cache.pos = len(prompt_ids)
        cache.k = cache.k.expand(-1, rows, -1, -1, -1).clone()
        cache.v = cache.v.expand(-1, rows, -1, -1, -1).clone()
        return cache, logits.float().expand(rows, -1)

    def step(self, cache: 'KVCache', tokens):
        """Append one token per row (a ``[rows]`` tensor or list); next-token logits."""
        torch = self.torch
        ids = torch.as_tensor(tokens, device=self.embed.device).view(-1, 1)
        with torch.no_grad():
            logits = self._forward(cache, ids, cache.pos)
        cache.pos += 1
        return logits.float()


@dataclass
class KVCache:
    """Keys and values of one answer batch, ``[layers, rows, heads, max_len, head_dim]``,
    filled up to position ``pos``."""

    k: object
    v: object
    pos: int

    def select(self, rows) -> None:
        """Keep the given rows (indices, repeats allowed), in that order: beam search's
        surviving hypotheses, each continuing its parent's keys and values."""
        import torch
        idx = torch.as_tensor(list(rows), dtype=torch.long, device=self.k.device)
        self.k = self.k.index_select(1, idx)
        self.v = self.v.index_select(1, idx)

