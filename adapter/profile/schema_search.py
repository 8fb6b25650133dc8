"""Schema of what `optimize` searches: the mirror stock on sale and the slider travel's limits.
The search reads these; `build` and `check` ignore them."""

from __future__ import annotations

from typing import Annotated

from pydantic import Field

from adapter.profile.fields import Strict, choice, quantity

StockSide = Annotated[float, Field(ge=10, le=60)]


class Search(Strict):
    """What `optimize` may choose from (the mirror angle and distance span the schema's
    ranges)."""

    stock_sides_mm: list[StockSide] = choice(
        "Square mirror sides on sale to choose from (mm, 10 to 60); `optimize --sizes` "
        "overrides them. The profile's own design.mirror.side_mm is always tried too.",
        default=[20.0, 25.0, 30.0, 40.0, 50.0],
        reason="the first-surface mirror squares commonly cut and sold (20-50 mm).",
        min_length=1,
    )
    min_travel_mm: float = quantity(
        "Least slider travel each way a proposed design keeps (the search lowers "
        "design.slider.travel_mm down to this where one end would spoil the view).",
        ge=1,
        le=20,
        default=2.0,
        reason="a print's error in b_m (layer steps, elephant's foot, the 0.25 mm pocket "
        "clearance) is under 1 mm; 2 mm each way covers it twice over.",
    )
    max_end_growth_pct: float = quantity(
        "How much larger d_min may be at either end of the slider travel than at the design b_m.",
        ge=0,
        le=400,
        default=50.0,
        reason="the travel tunes the baseline and absorbs print error; a room that fits the "
        "design must still fit the subject at both ends (the paper's design with +/-5 mm "
        "goes from 4.5 m to 8.9 m).",
    )
