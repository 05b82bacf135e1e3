#!/usr/bin/env python3
"""Checks the include graph of the source tree against the dependency order at the top of the
root CMakeLists.txt (its table of folders, highest first).

Rules, for every #include "..." of every C/C++ file in a listed folder F:
  - the included file's folder G is F itself or a folder listed above F;
  - twin/ and clients/ never include each other;
  - a folder marked (no DDS, no JSON) includes no DDS, CDR or JSON header and no generated IDL type
    (in services/sim only the DDS host files named in SIM_HOST may).
Also: every folder holding a CMakeLists.txt under services/, twin/ and clients/ is listed, and
every folder of tests/unit mirrors a listed source folder.

Usage: layering.py [ROOT]         check the tree at ROOT (default: this repository)
       layering.py --self-test    check that a planted violation of each rule is reported
"""
import pathlib
import re
import sys
import tempfile

TABLE_ROW = re.compile(r"^#\s+((?:idl|services|twin|clients)(?:/[\w.-]+)?)\s")
INCLUDE = re.compile(r'^\s*#\s*include\s*"([^"]+)"', re.M)
FOREIGN = re.compile(r'^\s*#\s*include\s*[<"](fastdds/|fastrtps/|fastcdr/|nlohmann/|dds/)', re.M)
SOURCE_SUFFIXES = {".hpp", ".cpp", ".h", ".c"}
# The DDS and JSON files of services/sim: the swarm over DDS, its result file (written and read),
# its scenario loader.
SIM_HOST = re.compile(r"^services/sim/(dds_\w+|result_json|sim_result|sim_main|scenario)\.(hpp|cpp)$")


def read_table(root):
    rows = []
    text = (root / "CMakeLists.txt").read_text()
    for line in text.splitlines():
        if not line.startswith("#"):
            if rows:
                break
            continue
        m = TABLE_ROW.match(line)
        if m:
            rows.append((m.group(1), "(no DDS, no JSON)" in line or "(core: no DDS, no JSON)" in line))
    return rows


def folder_of(path, folders):
    best = None
    for f in folders:
        if path == f or path.startswith(f + "/"):
            if best is None or len(f) > len(best):
                best = f
    return best


def check(root):
    root = pathlib.Path(root)
    rows = read_table(root)
    if not rows:
        return ["CMakeLists.txt: no dependency-order table found"]
    order = {folder: i for i, (folder, _) in enumerate(rows)}
    pure = {folder for folder, flag in rows if flag}
    idl_headers = set()
    for idl in (root / "idl").glob("*.idl"):
        idl_headers |= {idl.stem + ".h", idl.stem + "PubSubTypes.h"}
    errors = []
    for folder in order:
        if not (root / folder).is_dir():
            errors.append(f"CMakeLists.txt: listed folder {folder} does not exist")
    for cmake in sorted(root.glob("*/**/CMakeLists.txt")):
        rel = cmake.parent.relative_to(root).as_posix()
        top = rel.split("/")[0]
        if top in ("services", "twin", "clients") and rel != top and rel not in order:
            errors.append(f"{rel}: a source folder missing from the dependency-order table")
    unit = root / "tests" / "unit"
    for sub in sorted(p for p in unit.glob("*/*") if p.is_dir()):
        rel = sub.relative_to(unit).as_posix()
        if rel not in order:
            errors.append(f"tests/unit/{rel}: mirrors no source folder of the table")
    for folder in order:
        for path in sorted((root / folder).rglob("*")):
            if path.suffix not in SOURCE_SUFFIXES or not path.is_file():
                continue
            rel = path.relative_to(root).as_posix()
            text = path.read_text(errors="replace")
            is_pure = folder in pure and not SIM_HOST.match(rel)
            for m in INCLUDE.finditer(text):
                target = m.group(1)
                line = text.count("\n", 0, m.start()) + 1
                where = f"{rel}:{line}"
                if target in idl_headers:
                    if is_pure:
                        errors.append(f'{where}: includes the generated "{target}" in a DDS-free folder')
                    continue
                g = folder_of(target, order)
                if g is None:
                    continue  # a header of the same folder, or a third-party one
                if (folder.startswith("twin") and g.startswith("clients")) or (
                        folder.startswith("clients") and g.startswith("twin")):
                    errors.append(f'{where}: includes "{target}": twin/ and clients/ never include each other')
                elif order[g] > order[folder]:
                    errors.append(f'{where}: includes "{target}" of {g}, which is listed below {folder}')
            if is_pure:
                for m in FOREIGN.finditer(text):
                    line = text.count("\n", 0, m.start()) + 1
                    errors.append(f"{rel}:{line}: includes a DDS or JSON header in a DDS-free folder")
    return errors


def self_test():
    """Plants one violation of each rule in a small tree and expects each to be reported."""
    with tempfile.TemporaryDirectory() as tmp:
        root = pathlib.Path(tmp)
        (root / "CMakeLists.txt").write_text(
            "# order\n#   idl   x\n#   services/common  x (no DDS, no JSON)\n"
            "#   services/dds  x (DDS)\n#   twin/model x (no DDS, no JSON)\n#   clients/cli x\n\nproject(x)\n")
        (root / "idl").mkdir()
        (root / "idl" / "robot.idl").write_text("")
        files = {
            "services/common/a.hpp": '#include "services/dds/b.hpp"\n',
            "services/common/c.cpp": '#include <nlohmann/json.hpp>\n#include "robot.h"\n',
            "services/dds/b.hpp": '#include "services/common/a.hpp"\n',
            "twin/model/t.hpp": '#include "clients/cli/k.hpp"\n',
            "clients/cli/k.hpp": '#include "twin/model/t.hpp"\n',
            "services/extra/CMakeLists.txt": "",
            "tests/unit/services/nowhere/x_test.cpp": "",
        }
        for rel, text in files.items():
            (root / rel).parent.mkdir(parents=True, exist_ok=True)
            (root / rel).write_text(text)
        errors = "\n".join(check(root))
        expected = [
            'services/common/a.hpp:1: includes "services/dds/b.hpp" of services/dds, which is listed below services/common',
            "services/common/c.cpp:1: includes a DDS or JSON header in a DDS-free folder",
            'services/common/c.cpp:2: includes the generated "robot.h" in a DDS-free folder',
            'twin/model/t.hpp:1: includes "clients/cli/k.hpp": twin/ and clients/ never include each other',
            'clients/cli/k.hpp:1: includes "twin/model/t.hpp": twin/ and clients/ never include each other',
            "services/extra: a source folder missing from the dependency-order table",
            "tests/unit/services/nowhere: mirrors no source folder of the table",
        ]
        missing = [e for e in expected if e not in errors]
        unexpected = [e for e in errors.splitlines() if e not in expected]
        if missing or unexpected:
            print("layering self-test failed\nmissing:\n  " + "\n  ".join(missing) +
                  "\nunexpected:\n  " + "\n  ".join(unexpected))
            return 1
        print(f"layering self-test: all {len(expected)} planted violations reported")
        return 0


def main(argv):
    if len(argv) > 1 and argv[1] == "--self-test":
        return self_test()
    root = pathlib.Path(argv[1]) if len(argv) > 1 else pathlib.Path(__file__).resolve().parents[2]
    errors = check(root)
    if errors:
        print("layering: the include graph breaks the dependency order of CMakeLists.txt:")
        print("\n".join("  " + e for e in errors))
        return 1
    print(f"layering: every include follows the order of {len(read_table(root))} folders")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
