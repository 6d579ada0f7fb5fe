"""User-facing error base class shared by every package of the project.

The CLI turns any :class:`FtacError` into a one-line message and exit status 2; anything else
is a bug and keeps its traceback.
"""

__all__ = ["FtacError"]


class FtacError(Exception):
    """An error caused by the user's input or by a physical condition (not a bug).

    The message must be one line that names the file, the field and the reason where they apply.
    """
