# Rf, Rg (ANSI/IES TM-30-18 = CIE 224:2017 Rf), CCT, Duv by colour-science 0.4.7 of spectra
# sampled at 5 nm, 380-780 nm: CIE A, D65 (src/colour/data/*_1nm.csv at 5 nm steps), F1-F12
# (src/colour/data/cie_f1_f12_5nm.csv) and LED-like sums of Gaussians (peak_nm/fwhm_nm/weight).
import sys, numpy as np, colour, warnings
warnings.filterwarnings("ignore")
repo = sys.argv[1]
wl = np.arange(380, 781, 5)
def table(path, col=1):
    d = np.genfromtxt(f"{repo}/src/colour/data/{path}", delimiter=",")
    return np.interp(wl, d[:, 0], d[:, col], left=0, right=0)
def gauss(*bands):
    s = np.zeros(len(wl))
    for p, f, w in bands:
        s += w * np.exp(-0.5 * ((wl - p) / (f / np.sqrt(8 * np.log(2)))) ** 2)
    return s
spectra = [("A", table("cie_a_1nm.csv")), ("D65", table("cie_d65_1nm.csv"))]
spectra += [(f"F{n}", table("cie_f1_f12_5nm.csv", n)) for n in range(1, 13)]
leds = {
    "led_455_20+565_110": [(455, 20, 1.0), (565, 110, 0.75)],
    "led_450_18+545_100+630_80": [(450, 18, 1.0), (545, 100, 0.45), (630, 80, 0.35)],
    "led_455_20+535_60+631_12": [(455, 20, 0.5), (535, 60, 0.3), (631, 12, 0.9)],
    "led_445_22+590_130": [(445, 22, 1.0), (590, 130, 0.9)],
}
spectra += [(k, gauss(*v)) for k, v in leds.items()]
print("# name,cct_k,duv,rf,rg")
for name, v in spectra:
    sd = colour.SpectralDistribution(v, wl, name=name)
    q = colour.quality.colour_fidelity_index_ANSIIESTM3018(sd, additional_data=True)
    print(f"{name},{q.CCT:.3f},{q.D_uv:.6f},{q.R_f:.4f},{q.R_g:.4f}")
