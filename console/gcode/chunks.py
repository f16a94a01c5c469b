"""A program file read in chunks of whole lines: what the streaming decoder holds instead of the whole text.

ProgramChunks opens the file with the same bounds as read_program (a regular file, no larger
than gcode.max_program_mb: refused before reading; a line longer than MAX_LINE_BYTES is
refused too), reads it once to count its lines and keep the last chunk, then serves the
decoder: `lines` is a sequence of the file's lines that reads forward chunk by chunk (the
decoder's order) and re-reads from the start for any other order; `chunk_at(i)` gives the
chunk holding line i (its bytes, for the fast path).
Lines are split on \\n as split_lines does, a UTF-8 byte-order mark skipped.
"""

from __future__ import annotations

from console.gcode.tape import strip_bom
from console.profile.input_files import MB, InputRefused, read_chunks

CHUNK_BYTES = 2 * MB
SPLIT_AFTER = 64            # single lines read from a chunk before it is split into all of its lines
ITER_CHARS = 64 * 1024      # iteration splits this much text at a time (the dialect scan may stop early)
MAX_LINE_BYTES = 1 * MB     # a longer line is no part program (a NUL-filled file, a binary): refused


class Chunk:
    """Whole lines of the file: its bytes (each line ending in \n but perhaps the file's last), text, lines."""

    __slots__ = ("base", "data", "n_lines", "_text", "_lines", "_ends", "_reads")

    def __init__(self, base: int, data: bytes):
        self.base = base                    # index of its first line in the file
        self.data = data
        self.n_lines = data.count(b"\n") + (not data.endswith(b"\n"))
        self._text = self._lines = self._ends = None
        self._reads = 0

    @property
    def text(self) -> str:
        if self._text is None:
            from console.gcode.program import as_text
            self._text = as_text(self.data)
        return self._text

    @property
    def lines(self) -> list[str]:
        if self._lines is None:
            from console.gcode.program import split_lines
            self._lines = split_lines(self.text)
        return self._lines

    def line(self, k: int) -> str:
        """Its line k, decoding only that line while few are read (the fast path reads the rest).

        The same text as lines[k]: no UTF-8 sequence holds a \\n byte, so a line decodes alone as in the whole.
        """
        if self._lines is not None or self._reads >= SPLIT_AFTER:
            return self.lines[k]
        self._reads += 1
        if self._ends is None:
            import numpy as np
            self._ends = np.flatnonzero(np.frombuffer(self.data, dtype=np.uint8) == 10)
        from console.gcode.program import as_text
        start = int(self._ends[k - 1]) + 1 if k else 0
        end = int(self._ends[k]) if k < len(self._ends) else len(self.data)
        return as_text(self.data[start:end])

    def iter_lines(self):
        """Its lines in order, split ITER_CHARS of text at a time: a reader that stops early splits little."""
        if self._lines is not None:
            yield from self._lines
            return
        from console.gcode.program import split_lines
        text, pos = self.text, 0
        while pos < len(text):
            cut = text.find("\n", pos + ITER_CHARS)
            if cut < 0:
                yield from split_lines(text[pos:])
                return
            yield from text[pos:cut].split("\n")
            pos = cut + 1


class ProgramChunks:
    def __init__(self, path, profile, chunk_bytes: int = CHUNK_BYTES, scan=None):
        """scan(chunk): called on every chunk of the first read (the decoder looks for what it cannot stream)."""
        limit_mb = getattr(profile, "max_program_mb", 256.0)
        self.max_bytes = int(limit_mb * MB)
        self.limit_name = f"gcode.max_program_mb = {limit_mb:g} in the profile"
        self.path = path
        self.chunk_bytes = chunk_bytes
        self.n_lines = 0
        self.has_percent = False
        self.tail = None
        for chunk in self._read():
            self.n_lines = chunk.base + chunk.n_lines
            self.has_percent = self.has_percent or b"%" in chunk.data
            self.tail = chunk
            if scan is not None:
                scan(chunk)
        self._reader = None
        self.current = None
        self.lines = FileLines(self)

    def chunks(self):
        """Every chunk from the start (a fresh read)."""
        return self._read()

    def chunk_at(self, i: int) -> Chunk:
        """The chunk holding line i: forward from the last one served, else from the tail or the start."""
        c = self.current
        if c is not None and c.base <= i < c.base + c.n_lines:
            return c
        if self.tail is not None and i >= self.tail.base:
            return self.tail
        if c is None or i < c.base:
            self._reader = self._read()
        for c in self._reader:
            self.current = c
            if i < c.base + c.n_lines:
                return c
        raise IndexError(i)

    def _read(self):
        """Chunks of whole lines, the byte-order mark skipped; InputRefused as read_chunks refuses a file."""
        base, rest, first = 0, b"", True
        for block in read_chunks(self.path, self.max_bytes, self.limit_name, self.chunk_bytes):
            data = rest + block
            if first:
                data, first = strip_bom(data), False
            cut = data.rfind(b"\n") + 1 if block else len(data)
            if cut:
                chunk = Chunk(base, data[:cut])
                base += chunk.n_lines
                yield chunk
            rest = data[cut:]
            if len(rest) > max(MAX_LINE_BYTES, self.chunk_bytes):
                raise InputRefused(self.path, f"line {base + 1} is longer than {MAX_LINE_BYTES // MB} MB: "
                                              "not a part program, refused")


class FileLines:
    """The file's lines as a read-only sequence; cheap in file order, correct in any."""

    def __init__(self, source: ProgramChunks):
        self.source = source

    def __len__(self) -> int:
        return self.source.n_lines

    def __getitem__(self, i: int) -> str:
        if isinstance(i, slice) or i < 0:
            raise TypeError("FileLines reads one line at a time, counted from the start")
        if i >= self.source.n_lines:
            raise IndexError(i)
        c = self.source.chunk_at(i)
        return c.line(i - c.base)

    def __iter__(self):
        for chunk in self.source.chunks():
            yield from chunk.iter_lines()
