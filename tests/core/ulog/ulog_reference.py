#!/usr/bin/env python3
"""Independent reference decoder for the ULog tests (python struct only, no pyulog).

Written from the ULog specification, not from the C++ reader: it walks the 3-byte message
headers, keeps the 'F' definitions and 'A' subscriptions and unpacks 'D' rows of one topic with a
struct format string built from the definition (nested types expanded, trailing padding
tolerated). The numbers in ulog_reader_test.cpp / ulog_autopilot_test.cpp marked "reference
decoder" were printed by it:

  python3 ulog_reference.py FILE TOPIC [ROW ...]   rows of TOPIC (multi_id 0), count and rate
  python3 ulog_reference.py FILE --params NAME ... parameter values
"""
import math
import re
import struct
import sys

TYPES = {'int8_t': 'b', 'uint8_t': 'B', 'int16_t': 'h', 'uint16_t': 'H', 'int32_t': 'i',
         'uint32_t': 'I', 'int64_t': 'q', 'uint64_t': 'Q', 'float': 'f', 'double': 'd',
         'bool': '?', 'char': 'c'}


def messages(data):
    pos = 16
    while pos + 3 <= len(data):
        size, kind = struct.unpack_from('<HB', data, pos)
        if pos + 3 + size > len(data):
            return
        yield pos, chr(kind), data[pos + 3:pos + 3 + size]
        pos += 3 + size


def layout(formats, name, prefix=''):
    out = []
    for item in [x for x in formats[name].split(';') if x]:
        kind, field = item.split(' ')
        m = re.match(r'(\w+)(\[(\d+)\])?', kind)
        base, count, is_array = m.group(1), int(m.group(3) or 1), m.group(2) is not None
        if base == 'char':
            out.append((prefix + field, '%ds' % count))
        elif base in TYPES:
            for i in range(count):
                out.append((prefix + field + ('[%d]' % i if is_array else ''), TYPES[base]))
        else:
            for i in range(count):
                out += layout(formats, base, prefix + field + ('[%d]' % i if is_array else '') + '.')
    return out


def rows(data, topic):
    formats, subs, out = {}, {}, []
    for pos, kind, p in messages(data):
        if kind == 'F':
            name, fields = p.decode().split(':', 1)
            formats[name] = fields
        elif kind == 'A':
            multi_id, msg_id = struct.unpack_from('<BH', p)
            subs[msg_id] = (p[3:].decode(), multi_id)
        elif kind == 'D':
            msg_id, = struct.unpack_from('<H', p)
            if subs.get(msg_id) == (topic, 0):
                fields = layout(formats, topic)
                fmt = '<' + ''.join(f for _, f in fields)
                body = p[2:] + b'\0' * max(0, struct.calcsize(fmt) - (len(p) - 2))
                out.append((pos, dict(zip([n for n, _ in fields], struct.unpack_from(fmt, body)))))
    return out


def params(data, names):
    for _, kind, p in messages(data):
        if kind == 'P':
            key = p[1:1 + p[0]].decode()
            kind_name, name = key.split(' ')
            if name in names:
                print(name, struct.unpack('<' + TYPES[kind_name], p[1 + p[0]:])[0])


def euler_deg(w, x, y, z):
    roll = math.atan2(2 * (w * x + y * z), 1 - 2 * (x * x + y * y))
    pitch = math.asin(max(-1.0, min(1.0, 2 * (w * y - z * x))))
    yaw = math.atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))
    return [math.degrees(a) for a in (roll, pitch, yaw)]


def main():
    data = open(sys.argv[1], 'rb').read()
    if sys.argv[2] == '--params':
        params(data, sys.argv[3:])
        return
    found = rows(data, sys.argv[2])
    print('rows', len(found))
    if len(found) > 1:
        t0, t1 = found[0][1]['timestamp'], found[-1][1]['timestamp']
        print('first', t0, 'last', t1, 'rate_hz', (len(found) - 1) / ((t1 - t0) * 1e-6))
    for index in [int(a) for a in sys.argv[3:]]:
        pos, row = found[index]
        print(index, 'at byte', pos, {k: v for k, v in row.items() if not k.startswith('_padding')})
        if 'q[0]' in row:
            print('  roll/pitch/yaw deg', euler_deg(row['q[0]'], row['q[1]'], row['q[2]'], row['q[3]']))


if __name__ == '__main__':
    main()
