#!/usr/bin/env python3
"""Run a scenario in process through libhexsim from Python, with ctypes only.

    python3 run_scenario.py SCENARIO OUT_DIR [KEY=VALUE]...

The library is found as libhexsim.so.1 on the loader's path, or given by $HEXSIM_LIB.
"""
import ctypes
import ctypes.util
import json
import os
import sys


def load_library():
    """libhexsim with the prototypes of its C API (hexsim.h)."""
    path = os.environ.get("HEXSIM_LIB") or ctypes.util.find_library("hexsim") or "libhexsim.so.1"
    lib = ctypes.CDLL(path)
    sim = ctypes.c_void_p
    lib.hexsim_version.restype = ctypes.c_char_p
    lib.hexsim_open.argtypes = [ctypes.c_char_p, ctypes.c_char_p, ctypes.c_size_t]
    lib.hexsim_open.restype = sim
    lib.hexsim_set.argtypes = [sim, ctypes.c_char_p]
    lib.hexsim_run.argtypes = [sim, ctypes.c_char_p, ctypes.c_char_p]
    lib.hexsim_summary.argtypes = [sim]
    lib.hexsim_summary.restype = ctypes.c_char_p
    lib.hexsim_error.argtypes = [sim]
    lib.hexsim_error.restype = ctypes.c_char_p
    lib.hexsim_close.argtypes = [sim]
    return lib


def main(argv):
    if len(argv) < 3:
        print(__doc__, file=sys.stderr)
        return 2
    lib = load_library()
    err = ctypes.create_string_buffer(1024)
    sim = lib.hexsim_open(argv[1].encode(), err, len(err))
    if not sim:
        print(err.value.decode(), file=sys.stderr)
        return 1
    try:
        for setting in argv[3:]:
            if lib.hexsim_set(sim, setting.encode()) != 0:
                print(lib.hexsim_error(sim).decode(), file=sys.stderr)
                return 1
        rc = lib.hexsim_run(sim, argv[2].encode(), b"python-example")
        if rc < 0:
            print(lib.hexsim_error(sim).decode(), file=sys.stderr)
            return 1
        summary = json.loads(lib.hexsim_summary(sim).decode())
    finally:
        lib.hexsim_close(sim)
    alt = summary["metrics"]["altitude"]
    print(f"hexsim {lib.hexsim_version().decode()}: {summary['status']} after {summary['steps']} steps;"
          f" altitude max |error| {alt['max_abs_error']:.4g} m; controller {summary['controller']},"
          f" settings {summary['settings']}")
    return 0 if rc == 0 else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv))
