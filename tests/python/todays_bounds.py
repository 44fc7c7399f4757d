"""Known failures as bounds that allow improvement: a method that misses today must not miss by
more, and may miss by less (issue 16). The physical truth it misses is asserted separately,
under xfail(strict=False), so that it turns into a pass when the method gets there."""

# An error may grow by this much before the bound fails: run-to-run noise is far smaller (the
# bounded renders are deterministic), a real regression is larger. The absolute slack is in the
# error's unit (CIEDE2000 by default; pass a smaller one for fractions).
RELATIVE_SLACK, ABSOLUTE_SLACK = 0.05, 0.05


def assert_no_worse_than(error, today, what, absolute=ABSOLUTE_SLACK):
    limit = today * (1.0 + RELATIVE_SLACK) + absolute
    assert error <= limit, f"{what}: {error:.3f}, worse than today's {today:.3f} (bound {limit:.3f})"
