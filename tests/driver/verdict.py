"""How every driver check ends: its failures listed, or PASS; the exit status 1 or 0."""


def verdict(failures):
    if failures:
        print("FAIL:\n  " + "\n  ".join(failures))
        return 1
    print("PASS")
    return 0
