"""The LLM brain's answers: one pydantic schema per hook, validated into the hook's decision. Pure.

:func:`parse` turns a reply's text into the validated schema object, or raises
:class:`~exploreai.errors.ModelCallError` whose ``kind`` says what was wrong: ``refusal`` (the
model declined), ``invalid_json``, ``schema`` (JSON of the wrong shape), and, checked by the
hooks against what the run knows, ``unknown_id`` and ``unknown_category``.
"""

from __future__ import annotations

import json
import re
from typing import Literal, Optional

from pydantic import BaseModel, ConfigDict, Field, StrictInt, ValidationError

from ..errors import ModelCallError

__all__ = ["FAILURE_KINDS", "TRANSPORT_KINDS", "SCHEMAS", "TaskAnswer", "RankAnswer", "CaptureAnswer",
           "BlockedAnswer", "RecordAnswer", "VerifyRow", "VerifyAnswer", "TourAnswer", "PolicyAnswer", "ReviewAnswer",
           "parse", "json_schema"]

#: why a try's answer was not used: the transport's, then the answer's
TRANSPORT_KINDS = ("timeout", "rate_limit", "provider_error")
FAILURE_KINDS = TRANSPORT_KINDS + ("invalid_json", "schema", "unknown_id", "unknown_category", "refusal",
                                   "replay_mismatch")

Side = Literal["front", "left", "back", "right"]
_REFUSAL = re.compile(r"^\W*(i\s*(?:'m| am)\s+(?:sorry|unable)|sorry|i\s+(?:can(?:no|')t|won't|will not)|"
                      r"as an ai)", re.I)


class _Answer(BaseModel):
    model_config = ConfigDict(extra="ignore", frozen=True)


class TaskAnswer(_Answer):
    mode: Literal["complete", "target"]
    categories: list[str] = Field(default_factory=list)
    groups: Optional[list[list[str]]] = None
    notes: str = ""


class RankAnswer(_Answer):
    pick: Optional[str]
    why: str = ""


class CaptureAnswer(_Answer):
    views: list[Side]
    need: int = Field(ge=0, le=4)
    why: str = ""


class BlockedAnswer(_Answer):
    at_angle: list[Side] = Field(default_factory=list)
    other_way: bool = False
    why: str = ""


class RecordAnswer(_Answer):
    rationale: str = Field(min_length=1, max_length=400)


class VerifyRow(_Answer):
    trace: str
    retry: bool
    side: Literal["front", "left", "back", "right", ""] = ""
    why: str = ""


class VerifyAnswer(_Answer):
    decisions: list[VerifyRow]


# ask="plan": a decision made once and reused (a tour of targets, one capture policy, a table review)
class TourAnswer(_Answer):
    order: list[StrictInt]  # row numbers, the first to inspect first; an empty list: none worth inspecting now
    why: str = ""


class LabelPolicy(_Answer):
    free: int = Field(ge=1, le=4)
    wall: int = Field(ge=1, le=4)


class PolicyAnswer(_Answer):
    free: int = Field(ge=1, le=4)  # views needed when all four sides are reachable
    wall: int = Field(ge=1, le=4)  # views needed when only some are (against a wall, a stuck orbit)
    at_angle: bool = True  # a blocked orbit: capture the sides within reach at an angle
    other_way: bool = True  # a blocked orbit, first way round: go back and try the other way
    labels: dict[str, LabelPolicy] = Field(default_factory=dict)  # exceptions by category
    why: str = ""


class ReviewAnswer(_Answer):
    retry: dict[Side, list[StrictInt]]  # side to approach from -> row numbers; rows not listed are not retried
    why: str = ""


SCHEMAS: dict[str, type[_Answer]] = {"task": TaskAnswer, "rank": RankAnswer, "capture": CaptureAnswer,
                                     "blocked": BlockedAnswer, "record": RecordAnswer, "verify": VerifyAnswer,
                                     "tour": TourAnswer, "policy": PolicyAnswer, "review": ReviewAnswer}


def json_schema(hook: str) -> dict:
    """The response_format litellm sends for ``hook`` (providers without it get the schema in the prompt)."""
    return {"type": "json_schema", "json_schema": {"name": f"{hook}_answer", "schema": SCHEMAS[hook].model_json_schema()}}


def _json_text(text: str) -> str:
    """The JSON object in a reply (models sometimes wrap it in a ``` fence)."""
    s = text.strip()
    if s.startswith("```"):
        s = s.strip("`")
        s = s[4:] if s.lower().startswith("json") else s
    return s.strip()


def parse(hook: str, text: str) -> _Answer:
    """The reply ``text`` of ``hook`` as its validated schema object."""
    if not text or not text.strip():
        raise ModelCallError("invalid_json", "empty reply")
    body = _json_text(text)
    try:
        obj = json.loads(body)
    except json.JSONDecodeError as exc:
        if _REFUSAL.match(body):
            raise ModelCallError("refusal", body[:120]) from None
        raise ModelCallError("invalid_json", f"{exc.msg} at char {exc.pos}: {body[:80]!r}") from None
    if not isinstance(obj, dict):
        raise ModelCallError("schema", f"expected a JSON object, got {type(obj).__name__}")
    try:
        return SCHEMAS[hook].model_validate(obj)
    except ValidationError as exc:
        first = exc.errors()[0]
        where = ".".join(str(p) for p in first["loc"]) or "(root)"
        raise ModelCallError("schema", f"{where}: {first['msg']} (got {first.get('input')!r})"[:200]) from None
