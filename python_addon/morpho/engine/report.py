"""User-facing messages of a render: Blender's report (status bar, Info editor, and in
`blender -b` printed as "Error: ..."/"Warning: ..."), echoed to stdout when Blender has a UI,
so a user who started it from a terminal sees them too."""


class Reporter:
    def __init__(self, engine, echo, warnings=True):
        self._engine = engine
        self._echo = echo
        self._warnings = warnings  # False: warnings are dropped (previews)
        self._seen = set()
        self.errors = []

    def _send(self, level, text):
        message = f"Morpho: {text}"
        if (level, message) in self._seen:
            return
        self._seen.add((level, message))
        self._engine.report({level}, message)
        if self._echo:
            print(f"{level.title()}: {message}", flush=True)

    def info(self, text):
        self._send("INFO", text)

    def warning(self, text):
        if self._warnings:
            self._send("WARNING", text)

    def error(self, text):
        """An ERROR report makes the render fail: Blender shows it, `blender -b -f` prints it,
        writes no image and exits with status 1."""
        self.errors.append(text)
        self._send("ERROR", text)
