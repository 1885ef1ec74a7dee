"""The names that changed when the package took the C++ API's names, and the one refusal of each.

The package is 0.x: an old name is refused, with a message naming the new one, rather than kept as
an alias. ATTRIBUTES is {class: {old attribute: new}}, KEYWORDS {"Class.method": {old keyword: new}},
MODULE {old name in visforce: new}.
"""

from typing import Any, Dict, Mapping

ATTRIBUTES: Dict[str, Dict[str, str]] = {
    "TwoLinkArm": {
        "M": "mass_matrix",
        "C": "coriolis",
        "g": "gravity",
        "J_p": "jacobian",
        "dJ_p": "jacobian_derivative",
    },
}

KEYWORDS: Dict[str, Dict[str, str]] = {
    "PassivityController.update": {"F": "force", "f": "image"},
    "PassivityController.output": {"F": "force", "f": "image"},
}

MODULE: Dict[str, str] = {"MarginsResult": "MarginsReport"}


def renamed_attribute(owner: str, name: str, table: Mapping[str, str], missing: str = "") -> AttributeError:
    """The AttributeError for `owner.name`: naming the new name when `name` is an old one, else
    Python's own message (`missing`, or that of an object without the attribute)."""
    if name in table:
        return AttributeError(f"visforce: {owner}.{name} was renamed {table[name]}")
    return AttributeError(missing or f"{owner!r} object has no attribute {name!r}")


def _getattr_of(owner: str):
    table = ATTRIBUTES[owner]

    def __getattr__(self, name: str) -> Any:
        # Called only when the ordinary lookup fails, so existing attributes cost nothing more.
        raise renamed_attribute(owner, name, table)

    return __getattr__


def install(namespace: Mapping[str, Any]) -> None:
    """Gives each class of ATTRIBUTES found in `namespace` the __getattr__ that refuses its old names,
    and wraps each method of KEYWORDS so that its old keywords raise TypeError naming the new ones
    (python/src/renamed.cpp: the keywords' names are looked at only when a call has keywords)."""
    from . import _visforce

    for owner in ATTRIBUTES:
        cls = namespace.get(owner)
        if cls is not None:
            cls.__getattr__ = _getattr_of(owner)
    for qualname, table in KEYWORDS.items():
        owner, method = qualname.split(".")
        _visforce._refuse_keywords(namespace[owner], method, dict(table))
