"""tools/bootstrap.sh when the pinned LAMMPS source package has left the archive.

Debian unstable moves on: the pinned newest source disappears from the archive, and the
bootstrap must then fall back to the suite's current version with a WARNING line naming
it. The archive is simulated by an `apt-get` stub first on PATH (no network, no root):
it refuses the pinned version and "downloads" a small upstream tarball for
the version that the suite's index (a Sources file listed by `apt-get indextargets`)
names, as the real `apt-get source --download-only` does."""
import os
import subprocess
import sys
import tarfile
import tempfile

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
from wetagg_testlib import SOURCE, Checks  # noqa: E402

c = Checks()
BOOTSTRAP = os.path.join(SOURCE, "tools", "bootstrap.sh")

STUB = r"""#!/usr/bin/env bash
# apt-get stub: 'indextargets ...' lists a Sources index naming $STUB_CURRENT;
# 'source --download-only -qq lammps=VER' succeeds for the versions in $STUB_AVAILABLE
echo "stub apt-get $*" >> "$STUB_LOG"
if [ "$1" = indextargets ]; then echo "$STUB_SOURCES"; exit 0; fi
if [ "$1" = update ]; then exit 0; fi
spec=${@: -1}
ver=${spec#lammps=}
case " $STUB_AVAILABLE " in *" $ver "*) ;;
  *) echo "E: Can not find version '$ver' of package 'lammps'" >&2; exit 100 ;; esac
cp "$STUB_TARBALL" "lammps_${ver%-*}.orig.tar.gz"
"""


def make_tarball(path, date):
    top = tempfile.mkdtemp()
    os.makedirs(os.path.join(top, "lammps-x", "src"))
    with open(os.path.join(top, "lammps-x", "src", "version.h"), "w") as fh:
        fh.write(f'#define LAMMPS_VERSION "{date}"\n')
    with tarfile.open(path, "w:gz") as tar:
        tar.add(os.path.join(top, "lammps-x"), arcname="lammps-x")


def run(pin, available="", current=""):
    work = tempfile.mkdtemp(prefix="wetagg-boot-", dir=os.getcwd())
    stubdir = os.path.join(work, "bin")
    os.makedirs(stubdir)
    with open(os.path.join(stubdir, "apt-get"), "w") as fh:
        fh.write(STUB)
    os.chmod(os.path.join(stubdir, "apt-get"), 0o755)
    tarball = os.path.join(work, "fake.tar.gz")
    make_tarball(tarball, "31 Dec 2999")
    sources = os.path.join(work, "Sources")    # the suite's index as apt keeps it
    with open(sources, "w") as fh:
        fh.write("Package: lammps-data\nVersion: 1\n\n" +
                 (f"Package: lammps\nVersion: {current}\n" if current else ""))
    srclist = os.path.join(work, "wetagg-src.sources")
    open(srclist, "w").close()    # "present": the bootstrap must not touch /etc/apt
    env = dict(os.environ, PATH=stubdir + os.pathsep + os.environ["PATH"],
               WETAGG_CACHE=os.path.join(work, "cache"), WETAGG_DEB_SRC_LIST=srclist,
               WETAGG_PIN_NEWEST=pin, STUB_AVAILABLE=available, STUB_SOURCES=sources,
               STUB_TARBALL=tarball, STUB_LOG=os.path.join(work, "apt.log"))
    proc = subprocess.run([BOOTSTRAP, "source", "newest"], env=env, stdout=subprocess.PIPE,
                          stderr=subprocess.STDOUT, text=True, timeout=120)
    return proc.returncode, proc.stdout, os.path.join(work, "cache")


# 1. the pin is gone: fall back to the suite's current version, and say which
rc, out, cache = run("20260704+dfsg-2", available="29991231+dfsg-1", current="29991231+dfsg-1")
version_h = os.path.join(cache, "src-newest", "lammps", "src", "version.h")
c.check(rc == 0, f"pin missing: bootstrap exits 0 (got {rc})")
c.check("WARNING: the pinned lammps=20260704+dfsg-2 is no longer in the archive" in out,
        "pin missing: a WARNING names the missing pin")
c.check("WARNING: using LAMMPS source lammps=29991231+dfsg for 'newest' instead of the pinned "
        "20260704+dfsg-2" in out, "pin missing: a WARNING names the version used instead")
c.check(os.path.exists(version_h) and "31 Dec 2999" in open(version_h).read(),
        "pin missing: the fallback source is unpacked where the build looks for it")
c.check(open(os.path.join(cache, "src-newest", ".version")).read().strip() == "29991231+dfsg",
        "pin missing: the version used is recorded for later runs")
if rc != 0:
    print(out)

# 2. the pin is there: no fallback, no warning
rc, out, cache = run("20260704+dfsg-2", available="20260704+dfsg-2 29991231+dfsg-1",
                     current="29991231+dfsg-1")
c.check(rc == 0 and "WARNING" not in out and "lammps=20260704+dfsg" in out,
        f"pin present: used without a warning (exit {rc})")

# 3. nothing to be had (the index names no lammps): a clear error, non-zero exit
rc, out, cache = run("20260704+dfsg-2")
c.check(rc != 0 and "ERROR: could not download lammps=20260704+dfsg-2 nor the current lammps of "
        "unstable" in out, f"nothing available: exit {rc} with an ERROR naming both")
if rc == 0:
    print(out)

c.finish()
