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
