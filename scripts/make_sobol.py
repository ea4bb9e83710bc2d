"""Writes core/include/cudapt/sobol_matrices.h: the direction numbers of the first four Sobol
dimensions (van der Corput, then the primitive polynomials x + 1, x^2 + x + 1, x^3 + x + 1 with the
initial numbers 1; 1, 3; 1, 3, 1 of Joe and Kuo's table), 32 bits each, bit-reversed: the Owen scramble
works on reversed values, and reversal is linear over XOR, so a point's reversed coordinates are the XOR
of reversed direction numbers. Written as byte tables: for each byte of the index and each of its 256
values, the XOR of the four dimensions' numbers of its set bits, so that a point is four lookups
instead of a pass over the index's (about 16) set bits.

  python3 scripts/make_sobol.py
"""
from generated_header import write_header

# (degree s, coefficients a as bits of the inner terms, initial m_1..m_s) per dimension after the first.
POLYNOMIALS = [(1, 0, [1]), (2, 1, [1, 3]), (3, 1, [1, 3, 1])]


def directions(s, a, m_init):
    m = list(m_init)
    for k in range(s, 32):
        value = m[k - s] ^ (m[k - s] << s)
        for j in range(1, s):
            if (a >> (s - 1 - j)) & 1:
                value ^= m[k - j] << j
        m.append(value)
    return [(m[k] << (31 - k)) & 0xFFFFFFFF for k in range(32)]


def byte_tables():
    """[byte position][byte value][dimension]: the XOR of the reversed direction numbers of the value's bits."""
    dims = [[1 << (31 - k) for k in range(32)]] + [directions(*p) for p in POLYNOMIALS]
    reversed_dims = [[int(f"{v:032b}"[::-1], 2) for v in d] for d in dims]
    tables = []
    for position in range(4):
        table = []
        for value in range(256):
            entry = [0, 0, 0, 0]
            for bit in range(8):
                if (value >> bit) & 1:
                    for c in range(4):
                        entry[c] ^= reversed_dims[c][8 * position + bit]
            table.append(entry)
        tables.append(table)
    return tables


def main():
    rows = ",\n".join("      " + ", ".join(f"0x{v:08x}u" for v in entry)
                      for table in byte_tables() for entry in table)
    body = f"""// The four dimensions' reversed numbers for byte `position` (0: the lowest) of an index being `value`.
CUDAPT_HD inline const uint32_t* sobol_reversed_byte(uint32_t position, uint32_t value) {{
  alignas(16) static const uint32_t table[4 * 256 * 4] = {{
{rows}}};
  return table + 4 * (256 * position + value);
}}
"""
    print("wrote", write_header("sobol_matrices.h", "make_sobol.py",
                                "Bit-reversed direction numbers of Sobol dimensions 0-3, per byte of the index.", body))


if __name__ == "__main__":
    main()
