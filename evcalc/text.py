"""Safe printing: text that came from a user's file or command line, made fit to show.

The ground layer: every other layer may import it, and it imports nothing of evcalc.
"""


def printable(text: str) -> str:
    """Text with its control characters escaped (``\\x1b``), safe to show on a terminal."""
    if text.isprintable():
        return text
    return "".join(c if c.isprintable() else c.encode("unicode_escape").decode() for c in text)
