"""One row of the claims table: a checkable sentence of the paper and what this software gets."""

from __future__ import annotations

from dataclasses import asdict, dataclass

VERDICTS = ("reproduced", "partly", "not reproduced")


@dataclass(frozen=True)
class Claim:
    """The claim (the paper's words), its figure, the quantity computed here, its value, the
    verdict (:data:`VERDICTS`), where not reproduced an explanation grounded in a computation,
    and the value's source: the figure's dataset variables (``data/NAME.nc``) and the selection
    it is computed from, so that a reader can derive it again."""

    claim: str
    figure: str
    quantity: str
    value: str
    verdict: str
    explanation: str = ""
    source: str = ""

    def __post_init__(self) -> None:
        if self.verdict not in VERDICTS:
            raise ValueError(f"verdict={self.verdict!r}: valid are {', '.join(VERDICTS)}")

    def to_dict(self) -> dict:
        return asdict(self)
