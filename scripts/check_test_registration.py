#!/usr/bin/env python3
"""Every Catch2 test case is one ctest entry (issue 22): a case whose name
catch_discover_tests cannot pass through (a ';' split it into two entries
that matched nothing) would otherwise never run. The other direction, an
entry that matches no case, fails by itself (-w NoTests, test/CMakeLists.txt).

    scripts/check_test_registration.py BUILD_DIR MODULE...
"""
import os
import shlex
import subprocess
import sys


def main():
    build, modules = sys.argv[1], sys.argv[2:]
    listed = subprocess.run(["ctest", "--test-dir", build, "-N"], capture_output=True, text=True, check=True).stdout
    entries = [line.split(": ", 1)[1].strip() for line in listed.splitlines() if line.strip().startswith("Test")
               and ": " in line]
    # A cross build's executables run through its emulator (test/CMakeLists.txt).
    emulator = shlex.split(os.environ.get("SKIDVIO_EMULATOR", ""))
    failures = 0
    for module in modules:
        exe = "%s/bin/test_%s" % (build, module)
        # Catch2 v2 exits with the number of cases listed: not an error.
        names = subprocess.run(emulator + [exe, "--list-test-names-only"], capture_output=True, text=True).stdout.splitlines()
        names = [n for n in names if n.strip()]
        # ctest shows the prefix "core: " as "core:" (its trailing blank dropped).
        registered = {e[len(module) + 1:].strip() for e in entries if e.startswith(module + ":")}
        missing = [n for n in names if n not in registered]
        print("%s: %d test cases, %d ctest entries" % (module, len(names), len(registered)))
        for n in missing:
            print("  not a ctest entry: %r" % n)
        failures += len(missing)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
