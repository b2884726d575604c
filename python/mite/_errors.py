"""The exceptions of the mite package."""


def _split(problem):
    """("/robots/0/kind", "expected ...") from the CLI's "/robots/0/kind: expected ..."; the
    location is a JSON pointer, or a file (with line:column) for a problem with the file itself."""
    location, sep, message = problem.partition(": ")
    return (location, message) if sep else ("", problem)


class InvalidScenario(ValueError):
    """Bad input, refused before anything ran. ``problems`` holds every problem found as
    (location, message) pairs, the same as ``mite validate`` prints them, in its order."""

    def __init__(self, problems):
        self.lines = [str(p) for p in problems]
        self.problems = [_split(p) for p in self.lines]
        count = len(self.lines)
        super().__init__("invalid input (%d problem%s):\n  %s" % (count, "" if count == 1 else "s", "\n  ".join(self.lines)))


class SimulationFailure(RuntimeError):
    """The simulation itself failed (physics divergence, a non-finite result): ``mite run``'s
    exit code 3. Nothing was written."""
