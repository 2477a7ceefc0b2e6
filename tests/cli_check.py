"""What every CLI test script in tests/ needs: run the bsn binary, note each
failed check (by default without stopping, so one run shows every broken
promise), and exit with the verdict ctest reads.

A script imports it after putting tests/ on its path:

    sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
    from cli_check import CliCheck
    cli = CliCheck(sys.argv[1])
    cli.check(cli.run("sim", "--list").returncode == 0, "sim --list")
    cli.finish()
"""
import subprocess
import sys


class CliCheck:
    def __init__(self, bsn, stop_at_first_failure=False, timeout=30):
        self.bsn = bsn
        self.failures = []
        self._stop_at_first_failure = stop_at_first_failure
        self._timeout = timeout

    def run(self, *args, stdin=None, timeout=None):
        """Runs `bsn ARGS...`; returns the CompletedProcess (text output)."""
        return subprocess.run([self.bsn, *args], input=stdin, capture_output=True, text=True,
                              timeout=self._timeout if timeout is None else timeout)

    def check(self, condition, what):
        """Notes a failure (printing it) unless condition holds; True if it held."""
        if condition:
            return True
        self.failures.append(what)
        print("FAIL:", what)
        if self._stop_at_first_failure:
            sys.exit(1)
        return False

    def finish(self):
        """Prints the count and exits 1 if any check failed, else 0."""
        print("%d failure(s)" % len(self.failures))
        sys.exit(1 if self.failures else 0)
