#!/usr/bin/env python3
"""The floor plan as a test (issue 16): every #include "..." of every source folder against the table
of folders it may include. Link lines cannot catch a header-only violation; this can.

  tests/check-layering.py [ROOT]     check the tree at ROOT (default: the repository); exit 1 on a violation
  tests/check-layering.py --plant    check that planted violations are found (the test's own test)

Floors (README "Layout", docs/layering.md): core is the ground floor; kernels, tree, contact and
analysis stand on core and never on each other; the application wing core/app stands on them, run
<- pile <- study <- cli. tests and perf may include anything below them.

One reader per configuration key (issue 16 item 4): outside tests/ and perf/, a key is read by name
(Config::getFloat( "section.key" ), ...) only in a section's *Keys.cpp or *Params.cpp, whose typed
struct the rest of the code passes around.
"""
import os
import re
import shutil
import sys
import tempfile

LIBRARY = {"core", "kernels", "tree", "contact", "analysis"}
RUN = LIBRARY | {"core/app/run"}
PILE = {"core", "analysis", "core/app/run", "core/app/pile"}
STUDY = PILE | {"core/app/study"}
CLI = RUN | STUDY | {"core/app/cli"}
# folder -> folders its files may include (a folder's own files always included)
ALLOWED = {
    "core": {"core"},
    "kernels": {"core", "kernels"},
    "tree": {"core", "tree"},
    "contact": {"core", "contact"},
    "analysis": {"core", "analysis"},
    "core/app/run": RUN,
    "core/app/pile": PILE,
    "core/app/study": STUDY,
    "core/app/cli": CLI,
    "perf": CLI | {"perf"},
    "tests": CLI | {"perf", "tests"},
}
SOURCE = re.compile(r"\.(cpp|hpp|h|cc|inl|in)$")
INCLUDE = re.compile(r'^\s*#\s*include\s*"([^"]+)"')
KEY_READ = re.compile(r'\bget(Float|Int|Bool|String|FloatRows)\(\s*"[a-z_]+\.[A-Za-z_0-9]+"')
KEY_READERS = re.compile(r"(Keys|Params)\.cpp$")


def floor_of(rel):
    """The table's folder that holds a file (the longest matching prefix), or None."""
    best = None
    for folder in ALLOWED:
        if rel == folder or rel.startswith(folder + "/"):
            if best is None or len(folder) > len(best):
                best = folder
    return best


def included_folder(root, rel_file, target):
    """The table folder of an included file: a path from the root, or one beside the includer.
    None: not a file of this repository (a library's own header)."""
    beside = os.path.normpath(os.path.join(os.path.dirname(rel_file), target))
    for candidate in (beside, os.path.normpath(target)):
        if os.path.isfile(os.path.join(root, candidate)):
            return floor_of(candidate) or candidate
    return None


def check(root):
    violations = []
    for top in sorted({f.split("/")[0] for f in ALLOWED}):
        for dirpath, dirnames, filenames in os.walk(os.path.join(root, top)):
            dirnames.sort()
            for name in sorted(filenames):
                if not SOURCE.search(name):
                    continue
                rel = os.path.relpath(os.path.join(dirpath, name), root)
                floor = floor_of(rel)
                if floor is None:
                    violations.append(f"{rel}: folder not in the layering table (tests/check-layering.py)")
                    continue
                reads_keys = floor not in ("tests", "perf") and not KEY_READERS.search(name)
                with open(os.path.join(root, rel), encoding="utf-8", errors="replace") as f:
                    for number, line in enumerate(f, 1):
                        if reads_keys and KEY_READ.search(line):
                            violations.append(f"{rel}:{number}: reads a configuration key by name outside a "
                                              f"*Keys.cpp / *Params.cpp reader: {line.strip()}")
                        m = INCLUDE.match(line)
                        if not m:
                            continue
                        folder = included_folder(root, rel, m.group(1))
                        if folder is not None and folder not in ALLOWED[floor]:
                            violations.append(
                                f'{rel}:{number}: #include "{m.group(1)}" reaches {folder}/, which {floor}/ '
                                f"may not include (allowed: {', '.join(sorted(ALLOWED[floor]))})")
    return violations


def plant():
    """Copies the sources, plants an upward include and a sibling include, and expects both found."""
    repo = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    with tempfile.TemporaryDirectory() as tmp:
        for top in {f.split("/")[0] for f in ALLOWED}:
            shutil.copytree(os.path.join(repo, top), os.path.join(tmp, top),
                            ignore=lambda d, names: [n for n in names if os.path.isfile(os.path.join(d, n))
                                                     and not SOURCE.search(n)])
        clean = check(tmp)
        if clean:
            print("the copied tree already has violations:\n  " + "\n  ".join(clean))
            return 1
        with open(os.path.join(tmp, "core", "Units.hpp"), "a") as f:
            f.write('#include "core/app/run/RunDriver.hpp"\n')
        with open(os.path.join(tmp, "contact", "ContactSolver.cpp"), "a") as f:
            f.write('#include "tree/TreeGravity.hpp"\n')
        with open(os.path.join(tmp, "core", "app", "run", "RunDriver.cpp"), "a") as f:
            f.write('// const double t = c.getFloat( "run.t_end_s" );\n')
        found = check(tmp)
        expected = ["core/Units.hpp", "contact/ContactSolver.cpp", "core/app/run/RunDriver.cpp"]
        ok = len(found) == 3 and all(any(v.startswith(e + ":") for v in found) for e in expected)
        print(("planted violations found:\n  " if ok else "planted violations NOT all found:\n  ") +
              "\n  ".join(found))
        return 0 if ok else 1


def main():
    if sys.argv[1:] == ["--plant"]:
        return plant()
    root = sys.argv[1] if len(sys.argv) > 1 else os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    violations = check(root)
    for v in violations:
        print(v)
    print(f"layering: {len(violations)} violation(s)")
    return 1 if violations else 0


if __name__ == "__main__":
    sys.exit(main())
