"""Writes core/include/cudapt/thin_film_table.h: the spectral sensitivity of each scene-linear Rec.709
channel in Fourier form, for thin-film interference (Belcour and Barla 2017, "A Practical Extension to
Microfacet Theory for the Modeling of Varying Iridescence", as Cycles' Principled BSDF models Thin Film).

A film's reflectance at wavelength lambda has terms cos(m (2 pi D / lambda + phi)) for an optical path
difference D; a channel integrates them against its sensitivity S(lambda). So each channel needs
  C(D) = int S(lambda) cos(2 pi D / lambda) dlambda   and   S(D) = int S(lambda) sin(2 pi D / lambda) dlambda,
normalised by C(0) (a white film-less surface keeps its colour). They are integrated here directly over
the CIE 1931 2-degree colour-matching functions (1 nm steps), mapped to Rec.709 by the XYZ (D65) matrix.
Beyond the table's last D the integrals are below 1.5e-3 and taken as zero (the light is incoherent).
Needs colour-science for the CIE data (pip install colour-science): python3 scripts/make_thin_film_table.py"""
import colour
import numpy as np

from generated_header import float_rows, write_header

SIZE = 1024
MAX_OPD_NM = 16000.0  # the table's last optical path difference: past it the integrals are below 1.5e-3


def sensitivities():
    cmfs = colour.MSDS_CMFS["CIE 1931 2 Degree Standard Observer"]
    wavelengths = np.asarray(cmfs.wavelengths, dtype=np.float64)
    rgb = np.asarray(cmfs.values, dtype=np.float64) @ np.asarray(colour.RGB_COLOURSPACES["sRGB"].matrix_XYZ_to_RGB).T
    return wavelengths, rgb  # (n,), (n, 3): Rec.709 channels (negative lobes included)


def main():
    wavelengths, rgb = sensitivities()
    opd = np.linspace(0.0, MAX_OPD_NM, SIZE)
    phase = 2.0 * np.pi * opd[:, None] / wavelengths[None, :]  # (SIZE, n)
    step = np.diff(wavelengths)[None, :, None]
    integral = lambda f: (0.5 * (f[:, 1:] + f[:, :-1]) * step).sum(axis=1)  # trapezoids over wavelength
    real = integral(np.cos(phase)[:, :, None] * rgb[None])
    imag = integral(np.sin(phase)[:, :, None] * rgb[None])
    real, imag = real / real[0], imag / real[0]
    tail = np.abs(np.concatenate([real[-8:], imag[-8:]])).max()
    assert tail < 1.5e-3, f"the table ends before the light is incoherent: {tail:.2e}"
    rows = np.concatenate([real, imag], axis=1)  # per entry: real R, G, B, imaginary R, G, B
    body = f"""constexpr int kThinFilmTableSize = {SIZE};
constexpr float kThinFilmMaxOpd = {MAX_OPD_NM:.1f}f;  // nm: the last entry's optical path difference

// Entry i (optical path difference i / (size - 1) times the maximum): the channels' cosine integrals
// (k = 0-2), then their sine integrals (k = 3-5).
CUDAPT_HD inline float thin_film_entry(int i, int k) {{
  static const float table[kThinFilmTableSize * 6] = {{
{float_rows(rows)}
  }};
  return table[6 * i + k];
}}
"""
    path = write_header("thin_film_table.h", "make_thin_film_table.py",
                        "The Rec.709 channels' spectral sensitivities in Fourier form\n"
                        "(CIE 1931 2-degree observer) for thin-film interference.", body)
    print(f"wrote {path}; largest tail entry {tail:.1e}")


if __name__ == "__main__":
    main()
