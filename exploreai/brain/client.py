"""The model call edge: the one place the LLM brain does I/O.

:class:`LiteLLMClient` sends one try of a hook's call through ``litellm.completion`` (any
provider litellm knows, or an OpenAI-compatible local server via ``api_base``) and returns a
:class:`Completion` with tokens, latency and the cost litellm's offline price map gives
(``LITELLM_LOCAL_MODEL_COST_MAP=True``; a model the map lacks, a local one, costs 0). Failures
come back as :class:`~exploreai.errors.ModelCallError` with a ``kind``. API keys are litellm's
to read from the environment; nothing here takes one, and :func:`redact` strips any key's value
from the text an error carries before it is recorded.

``responder``: a callable ``(hook, messages) -> str | Exception`` whose result goes to litellm
as ``mock_response`` (litellm's own offline path: the request is built, the response parsed as
a provider's would be). Tests and the cost benchmark use it; tokens are then counted with
litellm's tokenizer for ``model`` from the real prompt and reply.
"""

from __future__ import annotations

import os
import re
import time
from dataclasses import dataclass
from typing import Callable, Protocol

from ..errors import ModelCallError

__all__ = ["Completion", "ModelClient", "LiteLLMClient", "redact", "price"]


@dataclass(frozen=True)
class Completion:
    text: str
    tokens_in: int
    tokens_out: int
    latency_s: float
    cost_usd: float


class ModelClient(Protocol):
    model: str
    replaying: bool  # a replay sleeps no backoff

    def call(self, hook: str, messages: list[dict], schema: dict) -> Completion:
        """One try; raises ModelCallError (timeout, rate_limit, provider_error, refusal, ...)."""
        ...


_SECRET_NAME = re.compile(r"(KEY|TOKEN|SECRET|PASSWORD)$", re.I)


def redact(text: str) -> str:
    """``text`` with the value of every secret-looking environment variable (``*_KEY``,
    ``*_TOKEN``, ...) replaced by ``***``, and anything shaped like an API key masked."""
    for name, value in os.environ.items():
        if _SECRET_NAME.search(name) and len(value) >= 8 and value in text:
            text = text.replace(value, "***")
    return re.sub(r"\b(sk|pk|rk)-[A-Za-z0-9_\-]{12,}", r"\1-***", text)


def _litellm():
    os.environ.setdefault("LITELLM_LOCAL_MODEL_COST_MAP", "True")  # never fetch the price map
    os.environ.setdefault("LITELLM_LOG", "ERROR")
    import litellm

    litellm.suppress_debug_info = True
    return litellm


def price(model: str, tokens_in: int, tokens_out: int) -> float:
    """US dollars for the tokens at the offline price map's list price (0 for an unmapped model)."""
    litellm = _litellm()
    try:
        a, b = litellm.cost_per_token(model=model, prompt_tokens=tokens_in, completion_tokens=tokens_out)
    except Exception:  # litellm raises its own (unmapped model, unknown provider): a local model is free
        return 0.0
    return float(a + b)


def _kind(exc: BaseException, litellm) -> str:
    if isinstance(exc, litellm.Timeout):
        return "timeout"
    if isinstance(exc, litellm.RateLimitError):
        return "rate_limit"
    if isinstance(exc, litellm.ContentPolicyViolationError):
        return "refusal"
    return "provider_error"


class LiteLLMClient:
    def __init__(self, model: str, *, api_base: str | None = None, timeout_s: float = 30.0,
                 responder: Callable[[str, list[dict]], object] | None = None, max_tokens: int = 300) -> None:
        self.model, self.api_base, self.timeout_s = model, api_base, timeout_s
        self.responder, self.max_tokens = responder, max_tokens
        self.replaying = False

    def __repr__(self) -> str:
        where = f", api_base={self.api_base!r}" if self.api_base else ""
        return f"LiteLLMClient({self.model!r}{where}{', scripted' if self.responder else ''})"

    def call(self, hook: str, messages: list[dict], schema: dict) -> Completion:
        litellm = _litellm()
        kwargs = dict(model=self.model, messages=messages, timeout=self.timeout_s, num_retries=0,
                      max_tokens=self.max_tokens, response_format=schema, drop_params=True)
        if self.api_base:
            kwargs["api_base"] = self.api_base
        if self.responder is not None:
            kwargs["mock_response"] = self.responder(hook, messages)
        t0 = time.perf_counter()
        try:
            resp = litellm.completion(**kwargs)
        except Exception as exc:  # litellm's exception tree maps every provider's errors
            raise ModelCallError(_kind(exc, litellm), redact(f"{type(exc).__name__}: {exc}")[:300]) from None
        latency = time.perf_counter() - t0
        choice = resp.choices[0]
        message = choice.message
        text = message.content or ""
        if getattr(message, "refusal", None) or choice.finish_reason == "content_filter":
            raise ModelCallError("refusal", redact(str(getattr(message, "refusal", "") or "content filtered"))[:200])
        if self.responder is not None:  # litellm's mock usage is a placeholder: count the real text
            t_in = litellm.token_counter(model=self.model, messages=messages)
            t_out = litellm.token_counter(model=self.model, text=text, count_response_tokens=True)
        else:
            usage = getattr(resp, "usage", None)
            t_in, t_out = int(getattr(usage, "prompt_tokens", 0) or 0), int(getattr(usage, "completion_tokens", 0) or 0)
        return Completion(text, t_in, t_out, latency, price(self.model, t_in, t_out))
