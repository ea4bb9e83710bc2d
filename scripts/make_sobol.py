"""Writes core/include/cudapt/sobol_matrices.h: the direction numbers of the first four Sobol
dimensions (van der Corput, then the primitive polynomials x + 1, x^2 + x + 1, x^3 + x + 1 with the
initial numbers 1; 1, 3; 1, 3, 1 of Joe and Kuo's table), 32 bits each, bit-reversed: the Owen scramble
works on reversed values, and reversal is linear over XOR, so a point's reversed coordinates are the XOR
of reversed direction numbers.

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


def main():
    dims = [[1 << (31 - k) for k in range(32)]] + [directions(*p) for p in POLYNOMIALS]
    reversed_dims = [[int(f"{v:032b}"[::-1], 2) for v in d] for d in dims]
    rows = ",\n".join("      " + ", ".join(f"0x{v:08x}u" for v in d) for d in reversed_dims)
    body = f"""CUDAPT_HD inline uint32_t sobol_reversed_direction(uint32_t dimension, uint32_t bit) {{
  static const uint32_t table[4 * 32] = {{
{rows}}};
  return table[dimension * 32 + bit];
}}
"""
    print("wrote", write_header("sobol_matrices.h", "make_sobol.py",
                                "Bit-reversed direction numbers of Sobol dimensions 0-3.", body))


if __name__ == "__main__":
    main()
