#!/usr/bin/env python3
"""Every source folder of services/, twin/ and clients/ has a README.md, and every file a README
names in backticks (`surface.hpp`, `services/sim/field_main.cpp`) exists: in the README's folder,
or as a path from the top of the tree. A file that moved leaves no stale README behind.

usage: folder_readmes.py ROOT     exit 1 naming every problem
       folder_readmes.py --self-test
"""
import pathlib
import re
import sys
import tempfile

SOURCE_SUFFIXES = {".cpp", ".hpp", ".js", ".mjs"}
NAMED = re.compile(r"`([\w./-]+\.(?:hpp|cpp|mjs|js|py|sh|idl))`")


def problems(root: pathlib.Path) -> list[str]:
    found = []
    for top in ("services", "twin", "clients"):
        for folder in sorted(p for p in (root / top).iterdir() if p.is_dir()):
            if not any(f.suffix in SOURCE_SUFFIXES for f in folder.iterdir() if f.is_file()):
                continue
            readme = folder / "README.md"
            rel = folder.relative_to(root)
            if not readme.is_file():
                found.append(f"{rel}: no README.md (purpose, files, how to run)")
                continue
            for name in sorted(set(NAMED.findall(readme.read_text(encoding="utf-8")))):
                if not ((folder / name).exists() or (root / name).exists()):
                    found.append(f"{rel}/README.md names `{name}`, which is neither in {rel} nor a path from the top")
    return found


def self_test() -> int:
    with tempfile.TemporaryDirectory() as tmp:
        root = pathlib.Path(tmp)
        for top in ("services", "twin", "clients"):
            (root / top).mkdir()
        (root / "services/a").mkdir()
        (root / "services/a/a.hpp").write_text("")
        (root / "services/b").mkdir()
        (root / "services/b/b.hpp").write_text("")
        (root / "services/b/README.md").write_text("| `b.hpp` | `gone.hpp` | `services/a/a.hpp` |\n")
        got = problems(root)
        want = ["services/a: no README.md", "services/b/README.md names `gone.hpp`"]
        ok = len(got) == 2 and all(any(g.startswith(w) for g in got) for w in want)
        print("\n".join(got))
        print("self-test:", "ok" if ok else "FAILED")
        return 0 if ok else 1


def main() -> int:
    if sys.argv[1:] == ["--self-test"]:
        return self_test()
    if len(sys.argv) != 2:
        print(__doc__, file=sys.stderr)
        return 2
    found = problems(pathlib.Path(sys.argv[1]))
    for p in found:
        print(p)
    print(f"folder_readmes: {len(found)} problem(s)")
    return 1 if found else 0


if __name__ == "__main__":
    sys.exit(main())
