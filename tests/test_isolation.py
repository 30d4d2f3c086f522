"""The wire between a cell's evaluator and the plugin's process: plain data both ways, and anything
else refused with a WireError before it is acted on (never unpickled, never an object array)."""

import json
import pickle

import numpy as np
import pytest

from benchsuite.isolation import WireError, pack, unpack


@pytest.mark.parametrize("array", [np.zeros((3, 4)), np.arange(6, dtype=np.int64).reshape(2, 3), np.array([True]),
                                   np.zeros((0, 2), np.float32), np.float32(1.5) * np.ones(1, np.float32)])
def test_numbers_arrive_as_they_left(array):
    header, received = unpack(pack({"op": "act", "n": 3}, array))
    assert header == {"op": "act", "n": 3}
    assert received.dtype == array.dtype and received.shape == array.shape and (received == array).all()
    received.fill(1)  # a writable copy, not a view of the message


def test_headers_with_lists_and_nested_values_round_trip():
    header = {"op": "continue", "suite": {"curve": [{"step": 1, "value": 2.5}], "curve_wall_s": [0.5]}}
    assert unpack(pack(header)) == (header, None)


def _framed(head: bytes, body: bytes = b"") -> bytes:
    return len(head).to_bytes(4, "little") + head + body


@pytest.mark.parametrize("data, reason", [
    (pickle.dumps(("done", {"key": "x"})), "without a whole header"),
    (_framed(b"not json"), "not JSON"),
    (_framed(b"[1, 2]"), "not a JSON object"),
    (_framed(b"\xff\xfe"), "not JSON"),
    (_framed(b'{"op": "act"}', b"extra"), "announces no array"),
    (_framed(b'{"op": "act", "dtype": "|O", "shape": [1]}', b"\0" * 8), "not numeric"),
    (_framed(b'{"op": "act", "dtype": "[(\'a\', \'O\')]", "shape": [1]}', b"\0" * 8), "not numeric"),
    (_framed(b'{"op": "act", "dtype": "<f8", "shape": [2]}', b"\0" * 8), "do not match its shape"),
    (_framed(b'{"op": "act", "dtype": "<f8", "shape": [-1]}'), "valid shape"),
    (_framed(b'{"op": "act", "dtype": "<f8", "shape": "big"}'), "valid shape"),
    (_framed(b'{"op": "act", "dtype": "<f8", "shape": [1e9]}'), "valid shape"),
    (_framed(json.dumps({"a": "[" * 10}).encode()[:5]), "not JSON"),
])
def test_anything_that_is_not_plain_data_is_refused(data, reason):
    with pytest.raises(WireError, match=reason):
        unpack(data)


def test_object_arrays_are_never_sent():
    with pytest.raises(WireError, match="numbers only"):
        pack({"kind": "actions"}, np.array([object()]))


def test_headers_that_hash_alike_are_encoded_apart():
    assert unpack(pack({"n": 1}))[0] == {"n": 1} and unpack(pack({"n": True}))[0] == {"n": True}
    assert unpack(pack({"n": 1.0}))[0] == {"n": 1.0}


def test_a_plugin_process_that_closes_its_pipe_and_lives_on_is_killed():
    import time

    from benchsuite.isolation import PluginFailed, PluginProcess, RemotePolicy

    def main(channel):
        channel.close()
        time.sleep(600)

    process = PluginProcess(main)
    with pytest.raises(PluginFailed, match="closed its pipe and was killed"):
        RemotePolicy(process).reset(1)
    process.close()


def _echo_in_a_child(messages: int):
    """A channel to a forked child that sends back each of ``messages`` messages it reads."""
    import os

    from benchsuite.isolation import Channel

    ours, theirs = Channel.pair()
    pid = os.fork()
    if pid == 0:
        ours.close()
        received = [theirs.recv() for _ in range(messages)]
        for header, array in received:  # all read first: the replies then arrive back to back
            theirs.send({**header, "kind": "echo"}, array)
        os._exit(0)
    theirs.close()
    return ours, pid


def test_a_message_larger_than_a_pipe_holds_crosses_whole():
    import os

    big = (np.arange(3 * 2**20) % 251).astype(np.uint8).reshape(3, 2**20)  # 3 MB; a pipe holds 64 kB
    channel, pid = _echo_in_a_child(1)
    channel.send({"op": "echo", "n": 7}, big)
    header, array = channel.recv()
    os.waitpid(pid, 0)
    assert header == {"op": "echo", "n": 7, "kind": "echo"} and array.dtype == big.dtype and (array == big).all()


def test_messages_that_arrive_together_are_read_apart_and_the_end_is_an_eof():
    import os

    channel, pid = _echo_in_a_child(3)
    sent = [({"op": "a", "i": i}, np.full(i + 1, i, np.int64)) for i in range(3)]
    for header, array in sent:
        channel.send(header, array)
    os.waitpid(pid, 0)  # the child has written all three replies and exited
    for header, array in sent:
        got, data = channel.recv()
        assert got == {**header, "kind": "echo"} and (data == array).all()
    with pytest.raises(EOFError):
        channel.recv()


@pytest.mark.parametrize("proc", ["mounted", "missing"])
def test_inherited_pipes_and_writable_files_become_dev_null_and_the_rest_stays(tmp_path, monkeypatch, proc):
    import os

    from benchsuite import isolation

    kept_r, kept_w = os.pipe()
    stray_r, stray_w = os.pipe()
    written, read = open(tmp_path / "w.txt", "w"), open(tmp_path / "w.txt")
    pid = os.fork()
    if pid == 0:  # the check runs in a child: the disarming is for good
        code = 1
        try:
            if proc == "missing":
                monkeypatch.setattr(os, "listdir", lambda path: (_ for _ in ()).throw(FileNotFoundError(path)))
            isolation._disarm_inherited_files(keep=(kept_r, kept_w))
            target = lambda fd: os.readlink(f"/proc/self/fd/{fd}")  # noqa: E731
            null = {target(fd) for fd in (stray_r, stray_w, written.fileno())} == {os.devnull}
            stays = target(read.fileno()) == str(tmp_path / "w.txt") and target(kept_w).startswith("pipe:")
            code = 0 if null and stays else 3
        finally:
            os._exit(code)
    _, status = os.waitpid(pid, 0)
    for fd in (kept_r, kept_w, stray_r, stray_w):
        os.close(fd)
    written.close(), read.close()
    assert os.waitstatus_to_exitcode(status) == 0
