"""Hostile design files for the fuzz tests: generated structures and values (hypothesis
strategies), written as TOML."""

import math

from hypothesis import strategies as st

__all__ = ["designs", "toml_text"]

#: numbers from harmless to hostile: zero, negative, tiny, huge, non-finite
NUMBERS = st.one_of(
    st.sampled_from([0.0, -1.0, 1e-300, 1e-12, 1e-6, 0.5, 1.0, 3.0, 50.0, 1e6, 1e19, 1e308,
                     math.inf, -math.inf, math.nan]),
    st.floats(-1e3, 1e3, allow_nan=False), st.integers(-10, 12))
VALUES = st.one_of(NUMBERS, st.sampled_from(["x", "top", "both", True]), st.just([1.0]),
                   st.just({}))
KEYS = {
    "membrane": ["length", "thickness", "width", "modulus", "area", "second_moment", "oops"],
    "scales": ["face", "count", "thickness", "gap", "contact_modulus", "length", "positions"],
    "imperfection": ["curvature_star"],
    "mesh": ["elements_per_segment", "max_element_length", "max_elements"],
    "contact": ["c1", "c2", "regularization"],
    "limits": ["membrane_strain", "bond_stress_star"],
    "classification": ["mode_ii_lobe", "mode_reach_star"],
    "bond": ["modulus", "shear_modulus", "thickness"],
}


def _toml_value(value) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        return "nan" if math.isnan(value) else ("inf" if value > 0 else "-inf") \
            if math.isinf(value) else repr(value)
    if isinstance(value, int):
        return str(value)
    if isinstance(value, str):
        return '"' + value + '"'
    if isinstance(value, list):
        return "[" + ", ".join(_toml_value(v) for v in value) + "]"
    return "{" + ", ".join(f"{k} = {_toml_value(v)}" for k, v in value.items()) + "}"


def toml_text(design: dict) -> str:
    lines = []
    for key, value in design.items():
        if key == "scales":
            for group in value:
                lines += ["[[scales]]"] + [f"{k} = {_toml_value(v)}" for k, v in group.items()]
        else:
            lines += [f"[{key}]"] + [f"{k} = {_toml_value(v)}" for k, v in value.items()]
    return "\n".join(lines) + "\n"


@st.composite
def designs(draw):
    base = {"membrane": {"length": 50.0, "thickness": 1.4, "width": 10.0, "modulus": 4.5}}
    if draw(st.booleans()):
        base["scales"] = [{"face": draw(st.sampled_from(["top", "bottom", "both"])),
                           "count": draw(st.integers(1, 12)), "thickness": 2.0, "gap": 0.5,
                           "contact_modulus": 3000.0}]
    for _ in range(draw(st.integers(0, 3))):  # none to three hostile edits
        table = draw(st.sampled_from(sorted(KEYS)))
        key, value = draw(st.sampled_from(KEYS[table])), draw(VALUES)
        if table == "scales":
            if "scales" in base:
                base["scales"][0][key] = value
        else:
            base.setdefault(table, {})[key] = value
    return base
