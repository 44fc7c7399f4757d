"""The speed-vs-accuracy Pareto front: configurations no other one beats in both time and error."""


def pareto_front(points):
    """Indices of the points (seconds, error) that no other point dominates (at most the time
    and at most the error, one of them strictly less), sorted by time."""
    order = sorted(range(len(points)), key=lambda i: (points[i][0], points[i][1]))
    front, best_error = [], float("inf")
    for i in order:
        if points[i][1] < best_error:
            front.append(i)
            best_error = points[i][1]
    return front


def fastest_at_least_as_accurate(points, error, exclude=()):
    """Index of the fastest point with error <= `error` (ties: the lower error), or None."""
    candidates = [i for i, (_, e) in enumerate(points) if e <= error and i not in exclude]
    if not candidates:
        return None
    return min(candidates, key=lambda i: (points[i][0], points[i][1]))
