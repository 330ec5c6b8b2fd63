#!/usr/bin/env python3
"""The STEP/IGES reader (OpenCASCADE) is loaded only by what reads a CAD file.

    check_lazy_cad_reader.py <condor> <file.step> <file.stl>

`condor check` of an STL file and `condor --version` must not load OpenCASCADE (LD_DEBUG=libs
lists every library the dynamic loader opens); `condor check` of a STEP file must load it and
read the file. A static build links the reader in: then the test is skipped (exit 77).
"""

import os
import subprocess
import sys


def loaded_libraries(args):
    env = dict(os.environ, LD_DEBUG="libs")
    p = subprocess.run(args, env=env, capture_output=True, text=True)
    opened = [line for line in p.stderr.splitlines() if "calling init:" in line]
    return p, opened


def main():
    condor, step, stl = sys.argv[1:4]
    _, at_version = loaded_libraries([condor, "--version"])
    if not any("libcondor_geometry" in line for line in at_version):
        print("condor is linked statically: the CAD reader is part of it")
        return 77
    for args in ([condor, "--version"], [condor, "check", stl]):
        p, opened = loaded_libraries(args)
        assert p.returncode == 0, (args, p.stdout, p.stderr[-2000:])
        occt = [line for line in opened if "libTK" in line or "libcondor_cad_reader" in line]
        assert not occt, f"{' '.join(args)} loaded OpenCASCADE: {occt[:3]}"
    p, opened = loaded_libraries([condor, "check", step])
    assert p.returncode == 0, (p.stdout, p.stderr[-2000:])
    assert any("libcondor_cad_reader" in line for line in opened), "the reader was not opened"
    assert any("libTKSTEP" in line for line in opened), "OpenCASCADE's STEP reader was not loaded"
    print(p.stdout.strip().splitlines()[-1] if p.stdout.strip() else "(no output)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
