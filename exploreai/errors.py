"""The one error tree of exploreai.

Every error the toolkit raises on purpose derives from :class:`ExploreAIError`, so a
notebook or CI job can catch one type. Messages name the file, the field and the value
that is wrong, in one line.
"""

from __future__ import annotations

__all__ = [
    "ExploreAIError",
    "SceneSpecError",
    "AppError",
    "UnknownAppError",
    "ActionError",
    "BridgeError",
    "EnvironmentSetupError",
    "RunFolderError",
    "QueryError",
    "ReadOnlyQueryError",
    "ManifestError",
    "BudgetExhausted",
    "DetectorError",
    "InjectionError",
    "ModelCallError",
    "ConfigError",
]


class ExploreAIError(Exception):
    """Base of every deliberate exploreai error."""


class SceneSpecError(ExploreAIError, ValueError):
    """A scene spec (YAML) is malformed or inconsistent.

    ``str(err)`` is one line: ``<file>: <field>: <problem> (got <value>)``.
    """

    def __init__(self, file: str, field: str, problem: str, value: object = None) -> None:
        self.file, self.field, self.problem, self.value = file, field, problem, value
        got = "" if value is None else f" (got {value!r})"
        super().__init__(f"{file}: {field}: {problem}{got}")


class AppError(ExploreAIError):
    """An application under test failed or was used wrongly (e.g. ``act`` before ``reset``)."""


class UnknownAppError(AppError, KeyError):
    """No app is registered under the requested id."""

    def __str__(self) -> str:  # KeyError would quote the message
        return str(self.args[0])


class ActionError(AppError, ValueError):
    """An action is not one the app understands, or its amount is out of range."""


class BridgeError(AppError):
    """An app behind the bridge (``bridge:tcp://HOST:PORT``) failed to answer as the protocol says.

    ``kind`` is one of ``refused`` (nothing listening), ``timeout`` (no reply in time),
    ``disconnected`` (the connection closed mid-run), ``malformed`` (a message that does not parse
    or does not fit the handshake: a frame of the wrong size, a non-finite pose), ``version`` (the
    two sides speak different protocol versions) or ``remote`` (the app reported an error of its
    own). ``str(err)`` is one line naming the address, the request and what was wrong.
    """

    KINDS = ("refused", "timeout", "disconnected", "malformed", "version", "remote")

    def __init__(self, kind: str, detail: str) -> None:
        self.kind, self.detail = kind, detail
        super().__init__(f"bridge {kind}: {detail}")


class EnvironmentSetupError(ExploreAIError, RuntimeError):
    """A native dependency could not be loaded (e.g. ``libusb-1.0`` for open3d)."""


class RunFolderError(ExploreAIError):
    """A run folder is missing a file, or a file in it is malformed. Names the file."""

    def __init__(self, file: str, problem: str) -> None:
        self.file, self.problem = file, problem
        super().__init__(f"{file}: {problem}")


class QueryError(ExploreAIError, ValueError):
    """A SPARQL query could not be parsed or run, or a preset got bad parameters."""


class ReadOnlyQueryError(QueryError):
    """An update (INSERT, DELETE, LOAD, CLEAR, ...) was sent through the read-only query API."""


class ManifestError(ExploreAIError, ValueError):
    """A manifest is missing, malformed, or does not match its frozen checksum. Names the file."""

    def __init__(self, file: str, field: str, problem: str) -> None:
        self.file, self.field, self.problem = file, field, problem
        super().__init__(f"{file}: {field}: {problem}")


class BudgetExhausted(ExploreAIError):
    """A run's budget is spent: its step budget (inputs sent to the app) or its wall-clock budget."""


class DetectorError(ExploreAIError):
    """Detector weights missing or unreadable, or a label mapping that does not fit the model."""


class InjectionError(ExploreAIError, ValueError):
    """An injection cannot be made as asked: an unknown kind, a count below 1, an output path that
    would overwrite something that is not an injected spec, or a scene with no room left for a change.

    ``str(err)`` is one line: ``inject: <field>: <problem> (got <value>)``.
    """

    def __init__(self, field: str, problem: str, value: object = None) -> None:
        self.field, self.problem, self.value = field, problem, value
        got = "" if value is None else f" (got {value!r})"
        super().__init__(f"inject: {field}: {problem}{got}")


class ModelCallError(ExploreAIError):
    """One call of a decision hook to a model failed, or its answer was unusable.

    ``kind`` is one of :data:`exploreai.brain.answers.FAILURE_KINDS` (``timeout``, ``rate_limit``,
    ``provider_error``, ``invalid_json``, ``schema``, ``unknown_id``, ``unknown_category``,
    ``refusal``, ``replay_mismatch``). The LLM brain records it against the ModelCall and falls
    back to the rules decision; a run never dies of one. ``str(err)`` is one line.
    """

    def __init__(self, kind: str, detail: str = "") -> None:
        self.kind, self.detail = kind, detail
        super().__init__(f"{kind}: {detail}" if detail else kind)


class ConfigError(ExploreAIError, ValueError):
    """A run's configuration holds a value it cannot run with (the message names the field and value)."""
