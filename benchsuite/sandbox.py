"""The plugin's process confined (Landlock, seccomp): it writes only in its folders, signals no one, sends nothing.

Landlock is Linux's unprivileged sandbox (5.13+; signal scoping since 6.12): a process restricts itself and
every child it starts, for good. The plugin's process does so before any plugin code runs, so that
its code cannot write the store, the committed results or the user's files; cannot kill or signal the
evaluator, the sweep or any process it did not start; cannot attach to them with ptrace (Landlock's
own rule); cannot reach the sweep's abstract unix sockets; and can open no network socket at all: no
TCP, no UDP, no raw socket (a seccomp filter, through libseccomp, refuses `socket` for the internet and
packet families, and io_uring, which could open one past it; where libseccomp is missing, Landlock's ABI
4+ still refuses TCP connect and bind). So what it reads goes nowhere over the network; it still reads
what the user can, and unix sockets stay. What it may write: its temporary folder (``TMPDIR``),
its working directory (the cell's scratch folder), its cell's checkpoint folder, ``/dev/null`` and
``/dev/shm``, and the folders listed in ``$BENCHSUITE_SANDBOX_WRITABLE`` (``:``-separated, e.g. a
TensorBoard log folder). ``BENCHSUITE_SANDBOX_NETWORK=on`` gives it the network back (a plugin that logs
to a tracking server); ``BENCHSUITE_SANDBOX=off`` turns the whole sandbox off. On a kernel without
Landlock the process runs unconfined, and `available` says so.
"""

from __future__ import annotations

import ctypes
import errno
import os
import socket
import tempfile
from collections.abc import Sequence
from pathlib import Path

SWITCH = "BENCHSUITE_SANDBOX"
WRITABLE = "BENCHSUITE_SANDBOX_WRITABLE"
NETWORK = "BENCHSUITE_SANDBOX_NETWORK"
CREATE_RULESET, ADD_RULE, RESTRICT_SELF = 444, 445, 446  # syscall numbers, the same on x86_64 and aarch64
VERSION_FLAG, PATH_BENEATH, NO_NEW_PRIVS = 1, 1, 38
# filesystem rights by the Landlock ABI that introduced them; all handled means all denied but the grants
FS_RIGHTS = {1: (1 << 13) - 1, 2: 1 << 13, 3: 1 << 14, 5: 1 << 15}  # v1: execute .. make_sym; refer; truncate; ioctl_dev
READ = 0b1101  # execute, read_file, read_dir
FILE_RIGHTS = 0b111 | 1 << 14 | 1 << 15  # what a rule on a file (not a folder) may grant
SCOPES = {6: 0b11}  # abstract unix sockets, signals
TCP = 0b11  # bind, connect (ABI 4); handled without a rule: both denied


SECCOMP_ALLOW, SECCOMP_REFUSE, MASKED_EQ = 0x7FFF0000, 0x00050000 | errno.EACCES, 7  # libseccomp's constants
INTERNET = (socket.AF_INET, socket.AF_INET6, socket.AF_PACKET)
LIBSECCOMP = "libseccomp.so.2"  # its soname since libseccomp 2.0


class _Ruleset(ctypes.Structure):
    _fields_ = [("handled_access_fs", ctypes.c_uint64), ("handled_access_net", ctypes.c_uint64),
                ("scoped", ctypes.c_uint64)]


class _PathBeneath(ctypes.Structure):
    _pack_ = 1
    _fields_ = [("allowed_access", ctypes.c_uint64), ("parent_fd", ctypes.c_int32)]


class _Compare(ctypes.Structure):  # libseccomp's struct scmp_arg_cmp
    _fields_ = [("arg", ctypes.c_uint), ("op", ctypes.c_int), ("datum_a", ctypes.c_uint64),
                ("datum_b", ctypes.c_uint64)]


_libc = ctypes.CDLL(None, use_errno=True)


def _off() -> bool:
    return os.environ.get(SWITCH, "").lower() in ("off", "0", "no")


def abi() -> int:
    """The kernel's Landlock ABI version; 0 without Landlock (or off through ``$BENCHSUITE_SANDBOX``)."""
    if _off():
        return 0
    version = _libc.syscall(CREATE_RULESET, None, ctypes.c_size_t(0), ctypes.c_uint32(VERSION_FLAG))
    return max(int(version), 0)


def available() -> str | None:
    """None when plugin processes are confined here; else why not (for the sweep's warning)."""
    if _off():
        return f"${SWITCH} is off"
    if abi() == 0:
        return "this kernel has no Landlock (Linux 5.13+)"
    return None


def confine(temporary: Path, writable: Sequence[Path] = ()) -> int:
    """Confine this process, and all it will start, as the module says; ``temporary`` becomes its temporary
    folder. Returns the ABI used (0: not confined). Raises OSError if the kernel
    refuses a rule: the caller must not run the plugin then."""
    version = abi()
    if version == 0:
        return 0
    _redirect_temporary_files(temporary)
    extra = [Path(p) for p in os.environ.get(WRITABLE, "").split(":") if p]
    handled = sum(bits for since, bits in FS_RIGHTS.items() if version >= since)
    scoped = sum(bits for since, bits in SCOPES.items() if version >= since)
    offline = os.environ.get(NETWORK, "").lower() not in ("on", "1", "yes")
    tcp = TCP if version >= 4 and offline else 0
    ruleset = _Ruleset(handled, tcp, scoped)
    size = ctypes.sizeof(ctypes.c_uint64) * (3 if version >= 6 else 2 if version >= 4 else 1)
    fd = _check(_libc.syscall(CREATE_RULESET, ctypes.byref(ruleset), ctypes.c_size_t(size), ctypes.c_uint32(0)))
    try:
        _allow(fd, Path("/"), READ)
        for folder in (temporary, *writable, *extra, Path("/dev/shm")):
            if folder.is_dir():
                _allow(fd, folder, handled)
        _allow(fd, Path("/dev/null"), handled & FILE_RIGHTS)
        _check(_libc.prctl(NO_NEW_PRIVS, 1, 0, 0, 0))
        _check(_libc.syscall(RESTRICT_SELF, fd, ctypes.c_uint32(0)))
    finally:
        os.close(fd)
    if offline:
        _refuse_network_sockets()
    return version


def _refuse_network_sockets() -> None:
    """A seccomp filter: `socket` of an internet or packet family, and io_uring, fail with EACCES. The family
    is compared on its low 32 bits, the int the kernel reads. Nothing where libseccomp is not installed."""
    try:
        lib = ctypes.CDLL(LIBSECCOMP, use_errno=True)  # by its soname: find_library would run ldconfig each cell
    except OSError:
        return
    lib.seccomp_init.restype, lib.seccomp_init.argtypes = ctypes.c_void_p, [ctypes.c_uint32]
    lib.seccomp_rule_add_array.argtypes = [ctypes.c_void_p, ctypes.c_uint32, ctypes.c_int, ctypes.c_uint,
                                           ctypes.POINTER(_Compare)]
    lib.seccomp_load.argtypes = lib.seccomp_release.argtypes = [ctypes.c_void_p]
    lib.seccomp_syscall_resolve_name.argtypes = [ctypes.c_char_p]
    context = lib.seccomp_init(SECCOMP_ALLOW)
    if not context:
        raise OSError(errno.ENOMEM, "seccomp: cannot make a filter")
    try:
        opening = lib.seccomp_syscall_resolve_name(b"socket")
        for family in INTERNET:
            _seccomp(lib.seccomp_rule_add_array(context, SECCOMP_REFUSE, opening, 1,
                                                ctypes.byref(_Compare(0, MASKED_EQ, 0xFFFFFFFF, family))))
        io_uring = lib.seccomp_syscall_resolve_name(b"io_uring_setup")
        if io_uring >= 0:  # a libseccomp older than io_uring cannot name it: the filter leaves it open then
            _seccomp(lib.seccomp_rule_add_array(context, SECCOMP_REFUSE, io_uring, 0, None))
        _seccomp(lib.seccomp_load(context))
    finally:
        lib.seccomp_release(context)


def _seccomp(result: int) -> None:
    if result < 0:  # libseccomp returns -errno
        raise OSError(-result, f"seccomp: {os.strerror(-result)}")


def _allow(ruleset_fd: int, path: Path, rights: int) -> None:
    target = os.open(path, os.O_PATH | os.O_CLOEXEC)
    try:
        rule = _PathBeneath(rights, target)
        _check(_libc.syscall(ADD_RULE, ruleset_fd, PATH_BENEATH, ctypes.byref(rule), ctypes.c_uint32(0)))
    finally:
        os.close(target)


def _redirect_temporary_files(temporary: Path) -> None:
    """Temporary files and matplotlib's cache into ``temporary``, a folder the process may write."""
    for name in ("TMPDIR", "MPLCONFIGDIR"):
        os.environ[name] = str(temporary)
    tempfile.tempdir = str(temporary)  # gettempdir() may have cached /tmp before the fork


def _check(result: int) -> int:
    if result < 0:
        errno = ctypes.get_errno()
        raise OSError(errno, f"Landlock: {os.strerror(errno)}")
    return result
