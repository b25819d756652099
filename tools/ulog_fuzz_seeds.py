"""Small seed logs for fuzz/ulog_reader_fuzz.cpp, cut from the real ULogs.

Each seed keeps, of one real file, the header, the flag bits (appended-data
flag and offsets cleared: the cut file has no appended data), the info
messages, the formats a few topics need (nested ones included), their
subscriptions, their first data messages, and the first logging, tagged
logging, dropout and sync messages: a few KiB that still exercise every
message type. Usage: ulog_fuzz_seeds.py REAL_ULOG_DIR OUT_DIR
"""
import os
import struct
import sys

TOPICS = {'sensor_gyro', 'sensor_combined', 'position_setpoint_triplet', 'vehicle_imu'}
DATA_PER_TOPIC = 3


def messages(data):
    pos = 16
    while pos + 3 <= len(data):
        size, kind = struct.unpack_from('<HB', data, pos)
        if pos + 3 + size > len(data):
            return
        yield pos, kind, data[pos + 3:pos + 3 + size]
        pos += 3 + size


def message(kind, body):
    return struct.pack('<HB', len(body), kind) + body


def seed(data):
    formats = {}
    for _, kind, body in messages(data):
        if kind == ord('F'):
            name, fields = body.decode('latin-1').split(':', 1)
            formats[name] = (body, fields)
    needed = set()

    def need(name):
        if name in needed or name not in formats:
            return
        needed.add(name)
        for field in formats[name][1].split(';'):
            if ' ' in field:
                need(field.split(' ')[0].split('[')[0])

    for t in TOPICS:
        need(t)
    out = bytearray(data[:16])
    ids, counts, seen, info = set(), {}, set(), 0
    for _, kind, body in messages(data):
        k = chr(kind)
        if k == 'B':
            out += message(kind, body[:8] + bytes(8) + bytes(len(body) - 16))
        elif k == 'I' and info < 8:
            info += 1
            out += message(kind, body)
        elif (k == 'F' and body.decode('latin-1').split(':', 1)[0] in needed):
            out += message(kind, body)
        elif k == 'A' and body[3:].decode('latin-1') in TOPICS:
            ids.add(struct.unpack_from('<H', body, 1)[0])
            out += message(kind, body)
        elif k == 'D':
            msg_id = struct.unpack_from('<H', body)[0]
            if msg_id in ids and counts.get(msg_id, 0) < DATA_PER_TOPIC:
                counts[msg_id] = counts.get(msg_id, 0) + 1
                out += message(kind, body)
        elif k in 'LCOS' and k not in seen:
            seen.add(k)
            out += message(kind, body)
    return bytes(out)


def with_appended_data(s):
    """The seed with its last message appended again as PX4 appends data:
    the incompat flag set and the offset of the appended part, which follows
    5 bytes of an unfinished message."""
    last = list(messages(s))[-1]
    offset = len(s) + 5
    out = bytearray(s) + bytes([200, 0, ord('D'), 0, 0]) + message(last[1], last[2])
    flags_at = 16 + 3  # the flag bits' body: compat[8], incompat[8], offsets[3]
    out[flags_at + 8] = 1
    struct.pack_into('<Q', out, flags_at + 16, offset)
    return bytes(out)


def main():
    src, dst = sys.argv[1], sys.argv[2]
    for name in sorted(os.listdir(src)):
        if name.endswith('.ulg'):
            with open(os.path.join(src, name), 'rb') as f:
                s = seed(f.read())
            with open(os.path.join(dst, name), 'wb') as f:
                f.write(s)
            print(f'{name}: {len(s)} bytes')
            if name == 'sample_log_small.ulg':
                with open(os.path.join(dst, 'appended.ulg'), 'wb') as f:
                    f.write(with_appended_data(s))


if __name__ == '__main__':
    main()
