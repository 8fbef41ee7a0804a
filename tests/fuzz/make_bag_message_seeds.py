#!/usr/bin/env python3
"""Writes fuzz_bag_messages's seeds (tests/fuzz/corpus/bag_messages/) from fuzz_bag's seed bags:
each message's serialized bytes, one file per distinct message type and topic (the first message
of each), with its reader's selector byte first (tests/fuzz/fuzz_input.hpp: BagMessageReader),
and the smallest bag whole behind selector 0 (the record framing check); and, as regressions
(tests/fuzz/regressions/bag_messages/), fuzz_bag's three in the same form. Reads ROS bag format 2.0
(wiki.ros.org/Bags/Format/2.0), uncompressed chunks. Run from anywhere. Deterministic."""
import os
import struct

HERE = os.path.dirname(os.path.abspath(__file__))
SELECTORS = {"sensor_msgs/PointCloud2": 1, "sensor_msgs/Image": 2, "sensor_msgs/CompressedImage": 3,
             "sensor_msgs/CameraInfo": 4, "tf2_msgs/TFMessage": 5, "tf/tfMessage": 5}


def fields(header):
    out, at = {}, 0
    while at < len(header):
        (n,) = struct.unpack_from("<I", header, at)
        key, _, value = header[at + 4:at + 4 + n].partition(b"=")
        out[key.decode()] = value
        at += 4 + n
    return out


def records(data, at=0):
    while at < len(data):
        (hl,) = struct.unpack_from("<I", data, at)
        header = fields(data[at + 4:at + 4 + hl])
        at += 4 + hl
        (dl,) = struct.unpack_from("<I", data, at)
        yield header, data[at + 4:at + 4 + dl]
        at += 4 + dl


def messages(path):
    data = open(path, "rb").read()
    assert data.startswith(b"#ROSBAG V2.0\n"), path
    connections = {}
    for header, body in records(data, 13):
        inner = records(body) if header["op"] == b"\x05" and header.get("compression") == b"none" else [(header, body)]
        for h, b in inner:
            if h["op"] == b"\x07":
                connections[h["conn"]] = (h["topic"].decode(), fields(b)["type"].decode())
            elif h["op"] == b"\x02":
                yield connections[h["conn"]], b


def put(folder, name, data):
    os.makedirs(os.path.join(HERE, folder), exist_ok=True)
    with open(os.path.join(HERE, folder, name), "wb") as f:
        f.write(data)


def first_messages(path, folder, prefix, only=None):
    """The first message of each topic and type of a bag, behind its selector."""
    seen = set()
    for (topic, kind), body in messages(path):
        if kind not in SELECTORS or (topic, kind) in seen or (only and kind != only):
            continue
        seen.add((topic, kind))
        put(folder, "%s_%s.msg" % (prefix, topic.strip("/").replace("/", "_")), bytes([SELECTORS[kind]]) + body)


def main():
    src = os.path.join(HERE, "corpus", "bag")
    bags = sorted(os.listdir(src))
    for bag in bags:
        first_messages(os.path.join(src, bag), "corpus/bag_messages", bag[:-4])
    smallest = min(bags, key=lambda b: os.path.getsize(os.path.join(src, b)))
    put("corpus/bag_messages", "records_" + smallest, b"\x00" + open(os.path.join(src, smallest), "rb").read())
    # fuzz_bag's regressions: the two framing defects whole, the 4 GB Image as its message.
    bad = os.path.join(HERE, "regressions", "bag")
    for bag in ("header_field_past_its_record.bag", "index_entry_outside_its_chunk.bag"):
        put("regressions/bag_messages", "records_" + bag, b"\x00" + open(os.path.join(bad, bag), "rb").read())
    first_messages(os.path.join(bad, "image_data_length_of_4gb.bag"), "regressions/bag_messages",
                   "image_data_length_of_4gb", only="sensor_msgs/Image")


if __name__ == "__main__":
    main()
