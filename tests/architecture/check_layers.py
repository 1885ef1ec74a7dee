#!/usr/bin/env python3
"""Checks that every #include in include/, src/, app/ and python/src/ respects the layers' dependencies.

The layer of a file comes from its path: include/visforce/<layer>/ holds the public headers,
src/<layer>/ the sources and private headers, app/ the command line, python/src/ the Python
package's bindings (like app/, on the public headers only). Prints one line per
violation (file:line: header: rule) and exits 1 if there is any.

  check_layers.py [--root DIR]   check the tree at DIR (default: this repository)
  check_layers.py --self-test    check fake trees: clean ones must pass, each bad include must be caught
"""

import argparse
import pathlib
import re
import sys
import tempfile

# The layers each layer may use (besides itself).
DEPS = {
    "core": [],
    "robot": ["core"],
    "sim": ["core"],
    "chain": ["core", "robot", "sim"],
    "spatial": ["core", "robot", "sim"],
    "analysis": ["core", "sim", "robot", "chain", "spatial"],
    "io": ["core", "sim", "robot", "chain", "spatial"],
    "mujoco": ["core", "sim", "io", "robot", "chain", "spatial"],
    "vision": ["core", "sim", "io", "robot", "spatial", "mujoco"],
    "run": ["core", "sim", "io", "robot", "chain", "spatial", "mujoco", "vision"],
    "sweep": ["core", "sim", "analysis", "io", "run", "robot", "chain"],
    "report": ["core", "sim", "io", "robot"],
    # visforce view's server: on everything that computes; a library of the command, not installed.
    "view": ["core", "sim", "analysis", "io", "run", "report", "robot", "chain", "spatial", "mujoco", "vision"],
}
# Layers built for the command and the Python package but not installed: the umbrella leaves them out.
UNINSTALLED_LAYERS = {"view"}
# Private headers another layer may include: the one number printer (any of core's), the
# integrators that the planar chain's and the spatial loop's simulations share with sim's (a template
# on Boost.Odeint, kept out of the public headers), and the rendered frames' list that every sampled
# loop keeps.
SHARED_PRIVATE = {"core"}
SHARED_PRIVATE_HEADERS = {"sim/integrate.hpp": ("chain", "spatial"), "sim/integrate_held.hpp": ("chain", "spatial"),
                          "sim/rendered_frames.hpp": ("chain", "mujoco")}
# Public headers outside the layers: the generated version and configuration (no dependencies,
# usable by all) and the umbrella (every layer, so for users of the library only).
VERSION_HEADER = "visforce/version.hpp"
CONFIG_HEADER = "visforce/config.hpp"
GENERATED_HEADERS = (VERSION_HEADER, CONFIG_HEADER)
UMBRELLA_HEADER = "visforce/visforce.hpp"
UMBRELLA_PATH = "include/" + UMBRELLA_HEADER
# The optional layers (CMake's VISFORCE_WITH_URDF, VISFORCE_WITH_MUJOCO, VISFORCE_WITH_VISION): outside
# its own layer, a header of one is included only under `#if VISFORCE_HAS_<...>`, so that a build
# without it compiles. vision, built only with mujoco (a configure error otherwise), includes mujoco freely.
OPTIONAL_LAYERS = {"robot": "VISFORCE_HAS_URDF", "chain": "VISFORCE_HAS_URDF", "spatial": "VISFORCE_HAS_URDF", "mujoco": "VISFORCE_HAS_MUJOCO", "vision": "VISFORCE_HAS_VISION", "view": "VISFORCE_HAS_VIEW"}
CONDITIONAL_RE = re.compile(r"^\s*#\s*(if|ifdef|ifndef|elif|else|endif)\b\s*(.*?)\s*$")

SOURCE_SUFFIXES = {".cpp", ".hpp", ".h", ".in"}
INCLUDE_RE = re.compile(r'^\s*#\s*include\s*([<"])([^>"]+)[>"]')

# Third-party libraries by include prefix; each rule takes (kind, layer, path) and returns
# None when allowed or the rule broken. kind is "public", "source", "app", "umbrella" or "version".
THIRD_PARTY = [
    ("Eigen", ("Eigen/", "unsupported/Eigen/"), lambda k, l, p: None),
    ("Boost", ("boost/",),
     lambda k, l, p: None if (k == "source" and ((l == "sim" and (p.suffix == ".cpp" or p.name == "integrate.hpp"))
                                                 or (l in ("chain", "spatial") and p.suffix == ".cpp")))
     else "<boost/...> only in src/sim/*.cpp, src/sim/integrate.hpp, src/chain/*.cpp and src/spatial/*.cpp"),
    ("yaml-cpp", ("yaml-cpp/",),
     lambda k, l, p: None if (k == "source" and l in ("io", "sweep"))
     else "<yaml-cpp/...> only in src/io and src/sweep"),
    ("TBB", ("tbb/", "oneapi/tbb/", "oneapi/tbb.h", "tbb.h"),
     lambda k, l, p: None if (k == "source" and l in ("analysis", "sweep")) or k == "python"
     else "<tbb/...> only in src/analysis, src/sweep and python/src"),
    ("NLopt", ("nlopt.hpp", "nlopt.h"),
     lambda k, l, p: None if (k == "source" and l == "analysis")
     else "<nlopt.hpp> only in src/analysis"),
    ("MuJoCo", ("mujoco/", "mujoco.h"),
     lambda k, l, p: None if (k == "source" and l in ("mujoco", "vision"))
     else "<mujoco/...> only in src/mujoco and src/vision"),
    ("KDL", ("kdl/",),
     lambda k, l, p: None if (k == "source" and l == "robot")
     else "<kdl/...> only in src/robot"),
    ("urdfdom", ("urdf_model/", "urdf_parser/", "urdf_world/", "urdf_sensor/", "urdf_exception/",
                 "urdf_model_state/", "console_bridge/"),
     lambda k, l, p: None if (k == "source" and l == "robot")
     else "<urdf_.../...> and <console_bridge/...> only in src/robot"),
    ("OpenCV", ("opencv2/",),
     lambda k, l, p: None if (k == "source" and l == "vision")
     else "<opencv2/...> only in src/vision"),
    ("OpenGL", ("EGL/", "GL/", "GLES"),
     lambda k, l, p: None if (k == "source" and l == "vision")
     else "<EGL/...>, <GL/...> only in src/vision"),
    # app/ links nlohmann_json itself, and the public headers it includes carry it anyway.
    ("nlohmann-json", ("nlohmann/",),
     lambda k, l, p: None if (k in ("public", "source")
                              and l in ("analysis", "io", "run", "mujoco", "sweep", "report", "view")) or k in ("app", "python")
     else "<nlohmann/...> not in core, sim or the version/umbrella headers"),
    ("cpp-httplib", ("httplib.h",),
     lambda k, l, p: None if (k == "source" and l == "view")
     else "<httplib.h> only in src/view"),
    ("CLI11", ("CLI/",),
     lambda k, l, p: None if k == "app" else "<CLI/...> only in app/"),
    ("pybind11", ("pybind11/",),
     lambda k, l, p: None if k == "python" else "<pybind11/...> only in python/src"),
]


def classify(root, path):
    """(kind, layer) of a file from its path relative to root, or (None, reason)."""
    rel = path.relative_to(root)
    parts = rel.parts
    if parts[0] == "app":
        return "app", None
    if parts[:2] == ("python", "src"):
        return "python", None
    if parts[0] == "include":
        inner = "/".join(parts[1:])
        if inner in GENERATED_HEADERS or inner in (h + ".in" for h in GENERATED_HEADERS):
            return "version", None
        if inner == UMBRELLA_HEADER:
            return "umbrella", None
        if len(parts) >= 4 and parts[1] == "visforce" and parts[2] in DEPS:
            return "public", parts[2]
        return None, "public header outside include/visforce/<layer>/"
    if parts[0] == "src":
        if len(parts) >= 3 and parts[1] in DEPS:
            return "source", parts[1]
        return None, "source outside src/<layer>/"
    return None, "not in include/, src/, app/ or python/src/"


# String literals are matched too, so that a "/*" inside one starts no comment.
TOKEN_RE = re.compile(r'"(?:\\.|[^"\\\n])*"|//[^\n]*|/\*.*?\*/', re.S)


def strip_comments(text):
    """The text with its comments blanked out, line breaks kept so line numbers stay right."""
    return TOKEN_RE.sub(lambda m: m.group(0) if m.group(0).startswith('"')
                        else re.sub(r"[^\n]", " ", m.group(0)), text)


def check_include(root, path, kind, layer, delim, header):
    """None when the include is allowed, or the rule it breaks."""
    own = [layer] if layer else []
    allowed_layers = own + DEPS.get(layer, []) if kind in ("public", "source") else []

    if header in GENERATED_HEADERS:
        return None
    if header == UMBRELLA_HEADER:
        return None if kind == "app" else "the umbrella header only outside the library (app/, users)"
    if header.startswith("visforce/"):
        target = header.split("/")
        if len(target) < 3 or target[1] not in DEPS:
            return "public header outside include/visforce/<layer>/"
        if kind == "version":
            return "the version header includes nothing of visforce"
        if kind in ("app", "umbrella", "python"):
            return None
        if target[1] in allowed_layers:
            return None
        return f"layer {layer} may use {', '.join(allowed_layers)} only, not {target[1]}"

    first = header.split("/")[0]
    if first in DEPS and (root / "src" / header).is_file():
        if kind == "source" and (first == layer or first in SHARED_PRIVATE or
                                 layer in SHARED_PRIVATE_HEADERS.get(header, ())):
            return None
        if kind == "source":
            return f"private header of {first}: only src/{first} may include it (or any layer, for core)"
        if kind in ("app", "python"):
            where = "app/" if kind == "app" else "python/src"
            return f"{where} includes public headers (include/visforce/...) only, no private header of src/"
        return "public headers include no private header of src/"

    for name, prefixes, rule in THIRD_PARTY:
        if any(header == p or (p.endswith("/") and header.startswith(p)) for p in prefixes):
            broken = rule(kind, layer, path)
            return None if broken is None else f"{name}: {broken}"

    if delim == '"':
        if kind in ("app", "python") and (path.parent / header).is_file() and ".." not in header:
            return None
        return "quoted include that is neither a public header, a private header of src/ nor app/'s own"
    return None  # the standard library and POSIX


def check_tree(root, out, stats=None):
    """Prints the violations under root; returns their count (stats, a dict, gets the files and includes seen)."""
    root = pathlib.Path(root).resolve()
    files = []
    for top in ("include", "src", "app", "python/src"):
        base = root / top
        if base.is_dir():
            files += [p for p in sorted(base.rglob("*")) if p.is_file() and p.suffix in SOURCE_SUFFIXES]
    count = 0
    includes = 0
    for path in files:
        rel = path.relative_to(root)
        kind, layer = classify(root, path)
        if kind is None:
            print(f"{rel}: (file): {layer}", file=out)
            count += 1
            continue
        text = strip_comments(path.read_text(encoding="utf-8"))
        guards = []  # the open #if conditions, an #else or #elif branch as None
        for number, line in enumerate(text.splitlines(), start=1):
            conditional = CONDITIONAL_RE.match(line)
            if conditional:
                directive, condition = conditional.groups()
                if directive in ("if", "ifdef", "ifndef"):
                    guards.append(condition if directive == "if" else None)
                elif directive in ("elif", "else") and guards:
                    guards[-1] = None
                elif directive == "endif" and guards:
                    guards.pop()
                continue
            match = INCLUDE_RE.match(line)
            if not match:
                continue
            delim, header = match.groups()
            includes += 1
            broken = check_include(root, path, kind, layer, delim, header)
            target = header.split("/")
            if (not broken and len(target) >= 3 and target[0] == "visforce" and target[1] in OPTIONAL_LAYERS
                    and layer not in OPTIONAL_LAYERS and OPTIONAL_LAYERS[target[1]] not in guards):
                broken = (f"the {target[1]} layer is optional: include it under "
                          f"#if {OPTIONAL_LAYERS[target[1]]} (visforce/config.hpp)")
            if broken:
                shown = f"<{header}>" if delim == "<" else f'"{header}"'
                print(f"{rel}:{number}: {shown}: {broken}", file=out)
                count += 1
    count += check_umbrella(root, out)
    if stats is not None:
        stats.update(files=len(files), includes=includes)
    return count


def check_umbrella(root, out):
    """The umbrella header includes every public header of every layer (its promise to users)."""
    umbrella = root / "include" / UMBRELLA_HEADER
    if not umbrella.is_file():
        return 0
    included = {m.group(2) for m in map(INCLUDE_RE.match, strip_comments(umbrella.read_text(encoding="utf-8")).splitlines()) if m}
    count = 0
    for header in sorted((root / "include" / "visforce").glob("*/*.hpp")):
        if header.parent.name in UNINSTALLED_LAYERS:
            continue
        name = header.relative_to(root / "include").as_posix()
        if name not in included:
            print(f"include/{UMBRELLA_HEADER}: does not include the public header \"{name}\"", file=out)
            count += 1
    return count


# A small tree that follows every rule; each case below adds one file to it.
CLEAN_TREE = {
    "include/visforce/version.hpp.in": "#pragma once\n#include <string_view>\n",
    "include/visforce/visforce.hpp": '#include "visforce/version.hpp"\n#include "visforce/config.hpp"\n'
                                     '#include "visforce/core/types.hpp"\n'
                                     '#if VISFORCE_HAS_MUJOCO\n#include "visforce/mujoco/plant.hpp"\n#endif\n'
                                     '#include "visforce/sim/closed_loop.hpp"\n#include "visforce/io/output.hpp"\n'
                                     '#include "visforce/report/plot.hpp"\n',
    "include/visforce/core/types.hpp": "#include <Eigen/Core>\n",
    "include/visforce/sim/closed_loop.hpp": '#include "visforce/core/types.hpp"\n',
    "include/visforce/io/output.hpp": '#include <nlohmann/json.hpp>\n#include "visforce/sim/closed_loop.hpp"\n',
    "include/visforce/report/plot.hpp": '#include "visforce/io/output.hpp"\n',
    "src/core/format.hpp": "#include <string>\n",
    "src/core/arm.cpp": '#include "visforce/core/types.hpp"\n#include "core/format.hpp"\n',
    "src/sim/simulation.cpp": '#include <boost/numeric/odeint.hpp>\n#include "core/format.hpp"\n',
    "src/sim/integrate.hpp": "#include <boost/numeric/odeint.hpp>\n",
    "src/chain/chain_simulation.cpp": '#include "sim/integrate.hpp"\n#include <boost/numeric/odeint.hpp>\n',
    "src/io/section.hpp": "#include <yaml-cpp/yaml.h>\n",
    "src/io/scenario.cpp": '#include "io/section.hpp"\n#include "visforce/io/output.hpp"\n'
                           '/*\n#include "visforce/report/plot.hpp"\n*/\n',
    "src/mujoco/handlers.hpp": "#include <mujoco/mujoco.h>\n",
    "src/mujoco/model.cpp": '#include "mujoco/handlers.hpp"\n#include "visforce/io/output.hpp"\n',
    "src/analysis/tune.cpp": "#include <nlopt.hpp>\n#include <oneapi/tbb/parallel_for.h>\n",
    "app/commands.hpp": "#include <CLI/CLI.hpp>\n",
    "app/main.cpp": '#include "commands.hpp"\n#include "visforce/visforce.hpp"\n#include "visforce/version.hpp"\n',
    "python/src/bindings.hpp": "#include <pybind11/pybind11.h>\n#include <nlohmann/json.hpp>\n",
    "python/src/run.cpp": '#include "bindings.hpp"\n#include <oneapi/tbb/parallel_for.h>\n'
                          '#include "visforce/run/run_scenario.hpp"\n',
    "include/visforce/config.hpp.in": "#pragma once\n",
    "include/visforce/mujoco/plant.hpp": '#include "visforce/io/output.hpp"\n',
    "src/run/run.cpp": '#include "visforce/config.hpp"\n#if VISFORCE_HAS_MUJOCO\n#include "visforce/mujoco/plant.hpp"\n'
                       '#endif\n',
}

# One bad file each: (path, text, a word the rule printed must contain).
BAD_CASES = [
    ("src/core/bad.cpp", '#include "visforce/sim/closed_loop.hpp"\n', "layer core"),
    ("src/analysis/bad.cpp", '#include "visforce/io/output.hpp"\n', "not io"),
    ("src/report/bad.cpp", '#include "io/section.hpp"\n', "private header of io"),
    ("include/visforce/io/bad.hpp", '#include "core/format.hpp"\n', "no private header"),
    ("include/visforce/sim/bad.hpp", '#include "visforce/io/output.hpp"\n', "layer sim"),
    ("app/bad.cpp", '#include "core/format.hpp"\n', "app/"),
    ("src/sim/bad.hpp", "#include <boost/numeric/odeint.hpp>\n", "Boost"),
    ("include/visforce/sim/bad.hpp", "#include <boost/numeric/odeint.hpp>\n", "Boost"),
    ("src/report/bad.cpp", "#include <yaml-cpp/yaml.h>\n", "yaml-cpp"),
    ("src/io/bad.cpp", "#include <tbb/parallel_for.h>\n", "TBB"),
    ("src/sweep/bad.cpp", "#include <nlopt.hpp>\n", "NLopt"),
    ("src/run/bad.cpp", "#include <mujoco/mujoco.h>\n", "MuJoCo"),
    ("include/visforce/robot/bad.hpp", "#include <kdl/chain.hpp>\n", "KDL"),
    ("src/sim/bad.cpp", "#include <urdf_parser/urdf_parser.h>\n", "urdfdom"),
    ("src/sim/bad.cpp", '#include "visforce/robot/robot_model.hpp"\n', "layer sim"),
    ("src/io/bad.cpp", '#include "sim/integrate.hpp"\n', "private header of sim"),
    ("src/chain/bad.hpp", "#include <boost/numeric/odeint.hpp>\n", "Boost"),
    ("include/visforce/mujoco/bad.hpp", "#include <mujoco/mujoco.h>\n", "MuJoCo"),
    ("src/sim/bad.cpp", "#include <nlohmann/json.hpp>\n", "nlohmann"),
    ("src/io/bad.cpp", "#include <CLI/CLI.hpp>\n", "CLI11"),
    ("src/run/bad.cpp", "#include <pybind11/pybind11.h>\n", "pybind11"),
    ("python/src/bad.cpp", '#include "io/section.hpp"\n', "python/src"),
    ("python/src/bad.cpp", "#include <CLI/CLI.hpp>\n", "CLI11"),
    ("src/sweep/bad.cpp", '#include "visforce/visforce.hpp"\n', "umbrella"),
    ("src/io/bad.cpp", '#include "../core/format.hpp"\n', "quoted include"),
    ("src/widgets/bad.cpp", "#include <string>\n", "outside src/<layer>/"),
    ("src/io/bad.cpp", '  #  include   "visforce/report/plot.hpp"  // spaced\n', "not report"),
    ("src/io/bad.cpp", 'const char* g = "runs/*.csv";\n#include "visforce/report/plot.hpp"\n', "not report"),
    ("src/run/bad.cpp", '#include "visforce/mujoco/plant.hpp"\n', "#if VISFORCE_HAS_MUJOCO"),
    ("app/bad.cpp", '#if VISFORCE_HAS_MUJOCO\n#else\n#include "visforce/mujoco/plant.hpp"\n#endif\n',
     "#if VISFORCE_HAS_MUJOCO"),
    ("include/visforce/config.hpp.in", '#include "visforce/core/types.hpp"\n', "includes nothing"),
]


def write_tree(root, files):
    for rel, text in files.items():
        path = root / rel
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text, encoding="utf-8")


def self_test():
    """0 when the clean tree passes and each bad case is reported, once, with its rule."""
    failures = 0
    with tempfile.TemporaryDirectory() as tmp:
        clean = pathlib.Path(tmp) / "clean"
        write_tree(clean, CLEAN_TREE)
        log = _Capture()
        if check_tree(clean, log) != 0:
            print("self-test: the clean tree was reported:\n" + log.text, end="")
            failures += 1
        for i, (rel, text, word) in enumerate(BAD_CASES):
            tree = pathlib.Path(tmp) / f"case{i}"
            files = {**CLEAN_TREE, rel: text}
            parts = pathlib.PurePosixPath(rel).parts
            if len(parts) == 4 and parts[:2] == ("include", "visforce") and rel.endswith(".hpp"):
                # A bad public header is still in the umbrella (under its #if when its layer is optional).
                line = f'#include "{rel.removeprefix("include/")}"\n'
                if parts[2] in OPTIONAL_LAYERS:
                    line = f"#if {OPTIONAL_LAYERS[parts[2]]}\n{line}#endif\n"
                files[UMBRELLA_PATH] += line
            write_tree(tree, files)
            log = _Capture()
            count = check_tree(tree, log)
            if count != 1 or rel not in log.text or word not in log.text:
                print(f"self-test: {rel} with {text.strip()!r}: expected one violation naming {word!r}, "
                      f"got {count}:\n{log.text}", end="")
                failures += 1
        # A public header the umbrella leaves out.
        tree = pathlib.Path(tmp) / "umbrella"
        write_tree(tree, {**CLEAN_TREE, "include/visforce/core/extra.hpp": "#include <string>\n"})
        log = _Capture()
        if check_tree(tree, log) != 1 or "visforce/core/extra.hpp" not in log.text:
            print(f"self-test: a public header missing from the umbrella was not reported once:\n{log.text}", end="")
            failures += 1
    print(f"self-test: clean tree, {len(BAD_CASES)} bad includes and an incomplete umbrella, {failures} failure(s)")
    return 1 if failures else 0


class _Capture:
    def __init__(self):
        self.text = ""

    def write(self, s):
        self.text += s


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--root", help="the tree to check (default: this repository)")
    parser.add_argument("--self-test", action="store_true")
    args = parser.parse_args()
    if args.self_test:
        return self_test()
    root = pathlib.Path(args.root or pathlib.Path(__file__).resolve().parents[2]).resolve()
    stats = {}
    count = check_tree(root, sys.stdout, stats)
    print(f"check_layers: {stats['files']} files, {stats['includes']} includes, {count} violation(s) in {root}")
    return 1 if count else 0


if __name__ == "__main__":
    sys.exit(main())
