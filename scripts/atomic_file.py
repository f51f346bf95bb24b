"""The scripts' one atomic write: the file appears complete or not at all (a temp file beside
it, renamed). Imported by the scripts in this folder (python3 scripts/X.py puts it on the path)."""
import os
import tempfile


def write_text_atomically(path, text):
    fd, tmp = tempfile.mkstemp(dir=os.path.dirname(os.path.abspath(path)))
    with os.fdopen(fd, "w") as f:
        f.write(text)
    os.replace(tmp, path)
