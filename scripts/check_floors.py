#!/usr/bin/env python3
"""The floors of docs/architecture.md, checked on the sources (ctest layout.floors).

Each library folder is a floor (src/gaitspace/{base,motion,gait,physics,render}/, and the
top-level controllers/ and experiments/ that DESIGN §1 fixes); a file may include headers of its own floor
and of floors below it, never above (experiments and render are side by side: neither includes
the other). Third-party headers are kept to their floors too: nothing below physics includes
MuJoCo, only the fit includes Ceres (the gait runtime links neither), only render and the viewer
include GL, and base includes none of Eigen, MuJoCo, Ceres or GL.

The umbrella src/gaitspace/gaitspace.h (the installed public API) sits above every floor but
render and tools.

Usage: scripts/check_floors.py [ROOT]   (exit 0 clean; 1 with every offending line listed)
"""
import pathlib
import re
import sys

FLOORS = {"base": 0, "motion": 1, "gait": 2, "physics": 3, "controllers": 4, "experiments": 5, "render": 5,
          "api": 6, "tools": 7}
# Offline gait files (the fit): the only ones that may include Ceres. The rest of gait/ is the
# runtime library (src/gaitspace/gait/CMakeLists.txt).
GAIT_OFFLINE = {"foot_contact", "fourier_fit", "gait_fit", "pca", "phase_alignment", "gait_cycles", "gait_events",
                "stride_period", "walk_segment"}
INCLUDE = re.compile(r'^\s*#\s*include\s*[<"]([^>"]+)[>"]')


def floor_of(path: pathlib.Path, root: pathlib.Path) -> str | None:
    rel = path.relative_to(root).parts
    if rel == ("src", "gaitspace", "gaitspace.h"):
        return "api"  # the installed umbrella: every public header, above the floors but render
    if rel[:2] == ("src", "gaitspace") and len(rel) > 3:
        return rel[2]
    if rel[0] in ("tools", "controllers", "experiments"):
        return rel[0]
    return None


def main() -> int:
    root = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else pathlib.Path(__file__).resolve().parent.parent)
    problems = []
    files = sorted(p for d in ("src", "controllers", "experiments", "tools") for p in (root / d).rglob("*")
                   if p.suffix in (".h", ".cc"))
    for path in files:
        floor = floor_of(path, root)
        if floor is None:
            problems.append(f"{path.relative_to(root)}: not in a floor's folder")
            continue
        if floor not in FLOORS:
            problems.append(f"{path.relative_to(root)}: unknown floor '{floor}' (add it to docs/architecture.md and here)")
            continue
        for n, line in enumerate(path.read_text().splitlines(), 1):
            m = INCLUDE.match(line)
            if not m:
                continue
            inc = m.group(1)
            where = f"{path.relative_to(root)}:{n}: {floor} includes {inc}"
            parts = inc.split("/")
            if parts[0] == "gaitspace" and len(parts) > 2 and parts[1] in ("controllers", "experiments"):
                problems.append(f"{where}: no such header (that floor is {parts[1]}/ at the top level)")
                continue
            if parts[0] in ("controllers", "experiments") and len(parts) == 2 and parts[1].endswith(".h"):
                parts = ["gaitspace"] + parts
            if parts[0] == "gaitspace":
                target = parts[1] if len(parts) > 2 else "base"
                if target not in FLOORS:
                    problems.append(f"{where}: not a floor's header")
                elif target != floor and (FLOORS[target] >= FLOORS[floor]):
                    problems.append(f"{where}: points up (or sideways) a floor")
                elif floor == "api" and target == "render":
                    problems.append(f"{where}: the public API has no render floor (EGL: the tool's own)")
            elif parts[0] == "mujoco" and FLOORS[floor] < FLOORS["physics"]:
                problems.append(f"{where}: MuJoCo below physics")
            elif parts[0] == "ceres" and not (floor == "gait" and path.stem in GAIT_OFFLINE):
                problems.append(f"{where}: Ceres outside the gait fit")
            elif (parts[0] in ("GL", "EGL", "GLFW") or inc in ("imgui.h",)) and floor not in ("render", "tools"):
                problems.append(f"{where}: GL outside render and the viewer")
            elif floor == "base" and (parts[0].startswith("Eigen") or parts[0] in ("mujoco", "ceres", "GL", "EGL")):
                problems.append(f"{where}: base depends on nothing but the standard library and lodepng")
    for p in problems:
        print(p)
    print(f"floors: {len(files)} files, {len(problems)} problems")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
