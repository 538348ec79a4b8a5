"""How every deploy check ends: each failure printed, or one ok line when there is none; the
check's exit code."""


def report(failures, ok_line):
    for failure in failures:
        print("FAIL:", failure)
    if not failures:
        print("ok:", ok_line)
    return 1 if failures else 0
