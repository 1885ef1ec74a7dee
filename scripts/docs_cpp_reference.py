#!/usr/bin/env python3
"""The manual's C++ API reference page: every public header, layer by layer, through Breathe.

    docs_cpp_reference.py INCLUDE_DIR DOXYGEN_XML_DIR > api/cpp.md

The headers and what each declares are read from the tree and from Doxygen's XML, so a new header,
class or function appears without an edit here. Each entity is rendered once, by its own directive
(a `doxygenfile` per header would declare the namespace again for every header).
"""
import pathlib
import re
import sys
import xml.etree.ElementTree as ET

# The layers in the order they depend on each other (docs/architecture.md).
LAYERS = ["core", "robot", "sim", "chain", "spatial", "analysis", "io", "mujoco", "vision", "run", "sweep", "report"]
# The command's own libraries, whose headers are not installed: not the library's API (docs/viewer.md).
NOT_INSTALLED = {"view"}
MEMBER_DIRECTIVES = {"function": "doxygenfunction", "enum": "doxygenenum", "typedef": "doxygentypedef",
                     "variable": "doxygenvariable", "define": "doxygendefine"}


def first_comment(header):
    """The header's opening comment, which says what it holds."""
    lines = []
    for line in header.read_text(encoding="utf-8").splitlines():
        if line.startswith("#pragma"):
            continue
        if not line.startswith("//"):
            break
        lines.append(line.lstrip("/").strip())
    return " ".join(lines)


def compounds(xml_dir):
    """{"visforce/core/arm.hpp": compounddef} of the files, and every namespace's members by the file that
    declares them (Doxygen lists a namespace's functions under the namespace, not under the file)."""
    files, members = {}, {}
    for c in ET.parse(xml_dir / "index.xml").getroot():
        if c.get("kind") not in ("file", "namespace"):
            continue
        d = ET.parse(xml_dir / f"{c.get('refid')}.xml").getroot().find("compounddef")
        if c.get("kind") == "file":
            files[d.find("location").get("file")] = d
            continue
        for m in d.iter("memberdef"):
            members.setdefault(m.find("location").get("file"), []).append(m)
    return files, members


def entities(d, members):
    """(directive, argument) for each top-level class and namespace member the file declares."""
    out = []
    classes = [(ic.text, ic.get("refid")) for ic in d.findall("innerclass")]
    names = {n for n, _ in classes}
    for name, refid in classes:
        enclosing = name.rsplit("::", 1)[0]
        if enclosing in names:  # nested: rendered with its class
            continue
        kind = "doxygenstruct" if refid.startswith("struct") else "doxygenclass"
        out.append((kind, name))
    for ic in d.findall("innerconcept"):
        out.append(("doxygenconcept", ic.text))
    for m in members + [m for sd in d.findall("sectiondef") for m in sd.findall("memberdef")]:
        directive = MEMBER_DIRECTIVES.get(m.get("kind"))
        if directive is None:
            continue
        q = m.find("qualifiedname")
        name = q.text if q is not None else m.find("name").text
        if m.get("kind") == "function":
            args = m.find("argsstring").text or "()"
            # The parameter list alone: what follows its closing parenthesis (noexcept, = delete) is not part of it.
            depth, end = 0, len(args)
            for i, ch in enumerate(args):
                depth += ch == "("
                depth -= ch == ")"
                if depth == 0 and ch == ")":
                    end = i + 1
                    break
            name += re.sub(r"\s+", " ", args[:end])
        out.append((directive, name))
    return out


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    include, xml_dir = pathlib.Path(sys.argv[1]), pathlib.Path(sys.argv[2])
    found = sorted(p.name for p in (include / "visforce").iterdir() if p.is_dir())
    unknown = [d for d in found if d not in LAYERS and d not in NOT_INSTALLED]
    if unknown:
        sys.exit(f"docs_cpp_reference: layers {unknown} are not in LAYERS: add them in dependency order")
    files, members = compounds(xml_dir)
    print("# C++ API\n")
    print("The public headers, layer by layer, with their doc comments. `#include \"visforce/visforce.hpp\"`")
    print("takes them all; the CMake target of a layer is `visforce::<layer>` ([C++](../cpp.md)).\n")
    for layer in LAYERS:
        headers = sorted((include / "visforce" / layer).glob("*.hpp"))
        if not headers:
            continue
        print(f"## {layer}\n")
        for h in headers:
            name = f"visforce/{layer}/{h.name}"
            if name not in files:
                sys.exit(f"docs_cpp_reference: Doxygen's XML has no file {name}")
            print(f"### `{name}`\n")
            summary = first_comment(h)
            if summary:
                print(summary + "\n")
            for directive, argument in entities(files[name], members.get(name, [])):
                print(f"```{{{directive}}} {argument}\n```\n")


if __name__ == "__main__":
    main()
