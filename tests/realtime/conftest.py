"""pytest for the real-time tests: a run in which every test was skipped (the machine too busy for their
timing, see loopback_test.py) exits 77, which ctest reports as Skipped; any failure keeps pytest's status.
SOLO_REALTIME_REQUIRED=1 turns such a skip into a failure (exit 1), for a machine that must run them."""
import os


def pytest_sessionfinish(session, exitstatus):
    reporter = session.config.pluginmanager.get_plugin("terminalreporter")
    if reporter is None or exitstatus != 0:
        return
    ran = sum(len(reporter.stats.get(k, [])) for k in ("passed", "failed", "error", "xfailed", "xpassed"))
    skipped = len(reporter.stats.get("skipped", []))
    if skipped and not ran:
        session.exitstatus = 1 if os.environ.get("SOLO_REALTIME_REQUIRED") == "1" else 77
