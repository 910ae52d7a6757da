"""The wheel's ``stride`` command: stride's own command line, run in this process.

``stride stub -AMPL`` (what Pyomo, AMPL and JuMP call), ``stride solve``, ``stride paper``,
``stride bench`` ... behave exactly as the Rust binary: the same output, ``.sol`` files and
exit codes. Only the extension module is imported (not NumPy, not Pyomo), so the command
starts quickly.
"""

from __future__ import annotations

import sys


def main() -> int:
    """Runs ``stride`` with ``sys.argv`` and exits with its status."""
    from stride import _native

    sys.stdout.flush()
    argv = ["stride", *sys.argv[1:]]
    code = _native.run_cli(argv)
    raise SystemExit(code)


if __name__ == "__main__":
    main()
