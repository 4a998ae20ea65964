#!/usr/bin/env python3
"""Independent C3D reader for tests/test_c3d.c (standard library only).

usage: c3d_reference.py FILE.c3d MARKERS.csv ANALOG.csv

Writes MARKERS.csv as frame,label,x,y,z (file units, 'nan' when the residual
says the sample is invalid) and ANALOG.csv as sample,label,value (scaled:
(raw - offset) * scale * gen_scale), values with repr() precision.
Written from the C3D format description alone (C3D.org "The C3D File Format
User Guide"), sharing no code with core/c3d.c.
"""
import math
import struct
import sys


def dec_float(b):
    # DEC (VAX F): the two 16-bit halves swapped against IEEE, exponent bias 2 larger.
    return struct.unpack('<f', bytes((b[2], b[3], b[0], b[1])))[0] / 4.0


class C3D:
    def __init__(self, data):
        self.d = data
        pblock = data[0]
        p = (pblock - 1) * 512
        proc = data[p + 3] - 83
        self.proc = proc
        self.end = '>' if proc == 3 else '<'
        self.params = {}
        self.read_params(p + 4)
        h = self.header_words()
        self.n_points = h[1]
        self.first, self.last = h[3], h[4]
        self.scale = self.f32_at(12)
        self.data_start = h[8]
        self.rate = self.f32_at(20)

    def u16(self, off):
        return struct.unpack(self.end + 'H', self.d[off:off + 2])[0]

    def i16(self, off):
        return struct.unpack(self.end + 'h', self.d[off:off + 2])[0]

    def f32_at(self, off):
        b = self.d[off:off + 4]
        if self.proc == 2:
            return dec_float(b)
        return struct.unpack(self.end + 'f', b)[0]

    def header_words(self):
        return [self.u16(2 * i) for i in range(256)]

    def read_params(self, off):
        groups = {}
        while True:
            n = struct.unpack('b', self.d[off:off + 1])[0]
            gid = struct.unpack('b', self.d[off + 1:off + 2])[0]
            if n == 0:
                break
            n = abs(n)
            name = self.d[off + 2:off + 2 + n].decode('latin-1').upper()
            q = off + 2 + n
            nxt = self.i16(q)
            body = q + 2
            if gid < 0:
                groups[-gid] = name
            else:
                t = struct.unpack('b', self.d[body:body + 1])[0]
                nd = self.d[body + 1]
                dims = list(self.d[body + 2:body + 2 + nd])
                v = body + 2 + nd
                count = 1
                for x in dims:
                    count *= x
                size = abs(t)
                raw = self.d[v:v + count * size]
                if t == -1:
                    val = raw.decode('latin-1')
                elif t == 1:
                    val = list(raw)
                elif t == 2:
                    val = [self.i16(v + 2 * i) for i in range(count)]
                else:
                    val = [self.f32_at(v + 4 * i) for i in range(count)]
                self.params[(gid, name)] = (t, dims, val)
            if nxt == 0:
                break
            off = q + nxt
        self.named = {}
        for (gid, name), val in self.params.items():
            self.named[(groups.get(gid, '?'), name)] = val

    def get(self, g, n, default=None):
        return self.named.get((g, n), (None, None, default))[2]

    def strings(self, g, n):
        out = []
        for suffix in [''] + [str(k) for k in range(2, 100)]:
            e = self.named.get((g, n + suffix))
            if e is None:
                if suffix:
                    break
                continue
            t, dims, val = e
            w = dims[0] if dims else len(val)
            for i in range(0, len(val), w):
                out.append(val[i:i + w].strip())
        return out

    def numbers(self, g, n):
        out = []
        for suffix in [''] + [str(k) for k in range(2, 100)]:
            e = self.named.get((g, n + suffix))
            if e is None:
                if suffix:
                    break
                continue
            out += e[2]
        return out


def main():
    c = C3D(open(sys.argv[1], 'rb').read())
    n_frames = c.last - c.first + 1
    end = c.get('TRIAL', 'ACTUAL_END_FIELD')
    start = c.get('TRIAL', 'ACTUAL_START_FIELD')
    if end is not None and start is not None:
        n_frames = (end[0] & 0xffff) + 65536 * (end[1] & 0xffff) - ((start[0] & 0xffff) + 65536 * (start[1] & 0xffff)) + 1
    n_pts = c.get('POINT', 'USED', [c.n_points])[0]
    labels = c.strings('POINT', 'LABELS')[:n_pts]
    is_float = c.scale < 0
    scale = abs(c.scale)
    n_an = c.get('ANALOG', 'USED', [0])[0]
    ratio = int(round(c.get('ANALOG', 'RATE', [0])[0] / c.get('POINT', 'RATE', [c.rate])[0])) if n_an else 0
    alabels = c.strings('ANALOG', 'LABELS')[:n_an]
    ascale = c.numbers('ANALOG', 'SCALE')
    aoffset = c.numbers('ANALOG', 'OFFSET')
    gen = c.get('ANALOG', 'GEN_SCALE', [1.0])[0]
    unsigned = (c.get('ANALOG', 'FORMAT', 'SIGNED') or '').strip().upper() == 'UNSIGNED'
    w = 4 if is_float else 2
    pos = (c.data_start - 1) * 512
    with open(sys.argv[2], 'w') as fm, open(sys.argv[3], 'w') as fa:
        fm.write('frame,label,x,y,z\n')
        fa.write('sample,label,value\n')
        for f in range(n_frames):
            for p in range(n_pts):
                if is_float:
                    x, y, z, r = (c.f32_at(pos + 4 * k) for k in range(4))
                    word = int(r)
                else:
                    x, y, z = (c.i16(pos + 2 * k) * scale for k in range(3))
                    word = c.i16(pos + 6)
                pos += 4 * w
                if word < 0:
                    x = y = z = math.nan
                fm.write('%d,%s,%r,%r,%r\n' % (f, labels[p], x, y, z))
            for s in range(ratio):
                for a in range(n_an):
                    if is_float:
                        raw = c.f32_at(pos)
                    else:
                        raw = c.u16(pos) if unsigned else c.i16(pos)
                    pos += w
                    off = aoffset[a] if a < len(aoffset) else 0
                    sc = ascale[a] if a < len(ascale) else 1
                    fa.write('%d,%s,%r\n' % (f * ratio + s, alabels[a], (raw - off) * sc * gen))


if __name__ == '__main__':
    main()
