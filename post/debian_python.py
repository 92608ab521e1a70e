"""The python3 on PATH may lack numpy and matplotlib; Debian's /usr/bin/python3 has both."""
import os
import sys


def ensure(modules=("numpy", "matplotlib")):
    """Re-run the calling script under /usr/bin/python3 when a module is missing here."""
    try:
        for name in modules:
            __import__(name)
    except ImportError:
        if sys.executable != "/usr/bin/python3" and os.path.exists("/usr/bin/python3"):
            os.execv("/usr/bin/python3", ["/usr/bin/python3"] + sys.argv)
        raise
