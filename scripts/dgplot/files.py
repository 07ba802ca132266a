"""Result files: the provenance commit and atomic writes (docs/design.md "Files": write to a temporary
name in the same folder, fsync, rename over the final name)."""
import os
import subprocess
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def git_commit():
    """HEAD of this checkout, with "-dirty" when tracked files differ from it."""
    try:
        c = subprocess.run(["git", "-C", ROOT, "rev-parse", "HEAD"], capture_output=True, text=True).stdout.strip()
        dirty = subprocess.run(["git", "-C", ROOT, "status", "--porcelain", "--untracked-files=no"],
                               capture_output=True, text=True).stdout.strip()
        return (c or "unknown") + ("-dirty" if dirty else "")
    except OSError:
        return "unknown"


def temporary_beside(path):
    """A new temporary file's (fd, name) in the folder of `path`, readable like any other result file
    (mkstemp makes it 0600)."""
    folder = os.path.dirname(os.path.abspath(path))
    fd, tmp = tempfile.mkstemp(dir=folder, prefix="." + os.path.basename(path) + ".")
    umask = os.umask(0)
    os.umask(umask)
    os.chmod(tmp, 0o666 & ~umask)
    return fd, tmp


def replace_atomically(path, write):
    """Calls write(tmp_name) on a temporary file beside `path`, fsyncs it and renames it over `path`."""
    fd, tmp = temporary_beside(path)
    os.close(fd)
    try:
        write(tmp)
        with open(tmp, "rb+") as f:
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


def write_atomically(path, data):
    """Writes str or bytes to `path` through a temporary file in the same folder."""
    def write(tmp):
        with open(tmp, "wb" if isinstance(data, bytes) else "w") as f:
            f.write(data)
    replace_atomically(path, write)
