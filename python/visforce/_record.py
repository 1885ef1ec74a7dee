"""Records: frozen dataclasses read from one of the JSON trees the library writes, and back.

A record's fields are the tree's keys, so `to_dict()` gives back the tree itself: the same keys, in
the same order, holding the same numbers. A key the file has only sometimes (a margin's "reason")
is None when absent and stays absent in to_dict(). A nested object is a record of its own where the
field says so (nested(...)), a list of [re, im] pairs a list of complex numbers (complex_list()).
"""

import copy
import dataclasses
from typing import Any, Dict, List, Optional, Type, TypeVar

# Two numbers of a file (a configuration of the two-link arm, a point of the plane).
Pair = List[float]

R = TypeVar("R", bound="Record")

_KEYS = "_keys"  # the tree's keys, in its order: which fields were there


def nested(cls: Type["Record"], *, many: bool = False) -> Any:
    """A field holding the record `cls` (a list of them with many=True), None when the tree has null."""
    return dataclasses.field(default=None, metadata={"record": cls, "many": many})


def beside(default_factory: Any = None) -> Any:
    """A field that is not in the tree: what the command line writes beside the JSON file."""
    kw = {"default_factory": default_factory} if default_factory else {"default": None}
    return dataclasses.field(repr=False, compare=False, metadata={"beside": True}, **kw)


def complex_list() -> Any:
    """A field holding the tree's [[re, im], ...] as a list of complex numbers."""
    return dataclasses.field(default=None, metadata={"complex": True})


@dataclasses.dataclass(frozen=True)
class Record:
    """The base of every result record: fields from a JSON tree, to_dict() back to it."""

    @classmethod
    def from_dict(cls: Type[R], tree: Dict[str, Any], where: str = "", **beside: Any) -> R:
        """The record of `tree`, a dict as the library's JSON file holds it, with the fields that are not
        in the file given as keywords. RuntimeError naming the key when the tree holds one the record
        does not know (the package and the library disagree)."""
        fields = {f.name: f for f in dataclasses.fields(cls) if not f.metadata.get("beside")}
        values: Dict[str, Any] = {}
        for key, item in tree.items():
            f = fields.get(key)
            if f is None:
                raise RuntimeError(f"visforce: {where or cls.__name__}: key {key!r} has no field in {cls.__name__}")
            values[key] = _read(f, item, f"{where or cls.__name__}.{key}")
        record = cls(**values, **beside)
        object.__setattr__(record, _KEYS, tuple(tree))
        return record

    def to_dict(self) -> Dict[str, Any]:
        """The JSON tree this record was read from, as a new dict: equal to the file read with json.load,
        key order included."""
        fields = {f.name: f for f in dataclasses.fields(self) if not f.metadata.get("beside")}
        return {key: _write(fields[key], getattr(self, key)) for key in self.__dict__.get(_KEYS, fields)}

    def __getitem__(self, key: Any) -> Any:
        # The results were dicts in earlier versions: say what to write now.
        raise TypeError(
            f"visforce: {type(self).__name__} is a record, no longer a dict: use its attributes "
            f"(.{key}) or to_dict()[{key!r}]"
        )


def _read(f: "dataclasses.Field[Any]", item: Any, where: str) -> Any:
    cls: Optional[Type[Record]] = f.metadata.get("record")
    if item is None:
        return None
    if cls is not None:
        if f.metadata.get("many"):
            return [cls.from_dict(e, f"{where}[{i}]") for i, e in enumerate(item)]
        return cls.from_dict(item, where)
    if f.metadata.get("complex"):
        return [complex(re, im) for re, im in item]
    return copy.deepcopy(item)


def _write(f: "dataclasses.Field[Any]", item: Any) -> Any:
    if item is None:
        return None
    if f.metadata.get("record") is not None:
        return [e.to_dict() for e in item] if f.metadata.get("many") else item.to_dict()
    if f.metadata.get("complex"):
        return [[z.real, z.imag] for z in item]
    return copy.deepcopy(item)


def short(x: Any) -> str:
    """A number in a repr: four significant digits; None as "none"."""
    if x is None:
        return "none"
    if isinstance(x, float):
        return f"{x:.4g}"
    return repr(x)

