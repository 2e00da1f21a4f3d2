// colour.mjs: linear sRGB -> CIELAB (D65 white, Y = 1) and CIEDE2000, for comparing the page with nkrender.

// IEC 61966-2-1 linear sRGB (BT.709 primaries, D65) to XYZ.
function srgbToXyz([r, g, b]) {
  return [0.4123908 * r + 0.3575843 * g + 0.1804808 * b, 0.2126390 * r + 0.7151687 * g + 0.0721923 * b,
          0.0193308 * r + 0.1191948 * g + 0.9505322 * b];
}

// CIE 15:2004 CIELAB against the space's white (linear sRGB (1, 1, 1)).
export function srgbToLab(rgb) {
  const white = srgbToXyz([1, 1, 1]);
  const f = (t) => (t > (6 / 29) ** 3 ? Math.cbrt(t) : t / (3 * (6 / 29) ** 2) + 4 / 29);
  const [fx, fy, fz] = srgbToXyz(rgb).map((v, i) => f(v / white[i]));
  return [116 * fy - 16, 500 * (fx - fy), 200 * (fy - fz)];
}

// Sharma, Wu & Dalal 2005, "The CIEDE2000 color-difference formula: implementation notes", eqs. 1-22.
export function ciede2000([L1, a1, b1], [L2, a2, b2]) {
  const rad = Math.PI / 180, deg = 180 / Math.PI;
  const Cab = (Math.hypot(a1, b1) + Math.hypot(a2, b2)) / 2;
  const G = 0.5 * (1 - Math.sqrt(Cab ** 7 / (Cab ** 7 + 25 ** 7)));
  const ap1 = (1 + G) * a1, ap2 = (1 + G) * a2;
  const Cp1 = Math.hypot(ap1, b1), Cp2 = Math.hypot(ap2, b2);
  const hue = (b, ap) => (b === 0 && ap === 0 ? 0 : (Math.atan2(b, ap) * deg + 360) % 360);
  const hp1 = hue(b1, ap1), hp2 = hue(b2, ap2);
  const dL = L2 - L1, dC = Cp2 - Cp1;
  let dh = 0;
  if (Cp1 * Cp2 !== 0) dh = Math.abs(hp2 - hp1) <= 180 ? hp2 - hp1 : hp2 - hp1 > 180 ? hp2 - hp1 - 360 : hp2 - hp1 + 360;
  const dH = 2 * Math.sqrt(Cp1 * Cp2) * Math.sin((dh / 2) * rad);
  const Lp = (L1 + L2) / 2, Cp = (Cp1 + Cp2) / 2;
  let hp = hp1 + hp2;
  if (Cp1 * Cp2 !== 0) hp = Math.abs(hp1 - hp2) <= 180 ? hp / 2 : hp1 + hp2 < 360 ? (hp + 360) / 2 : (hp - 360) / 2;
  const T = 1 - 0.17 * Math.cos((hp - 30) * rad) + 0.24 * Math.cos(2 * hp * rad) + 0.32 * Math.cos((3 * hp + 6) * rad) -
            0.2 * Math.cos((4 * hp - 63) * rad);
  const dTheta = 30 * Math.exp(-(((hp - 275) / 25) ** 2));
  const RC = 2 * Math.sqrt(Cp ** 7 / (Cp ** 7 + 25 ** 7));
  const SL = 1 + (0.015 * (Lp - 50) ** 2) / Math.sqrt(20 + (Lp - 50) ** 2);
  const SC = 1 + 0.045 * Cp, SH = 1 + 0.015 * Cp * T;
  const RT = -Math.sin(2 * dTheta * rad) * RC;
  return Math.sqrt((dL / SL) ** 2 + (dC / SC) ** 2 + (dH / SH) ** 2 + RT * (dC / SC) * (dH / SH));
}

// Some of Sharma et al.'s Table 1 pairs (L1, a1, b1, L2, a2, b2, ΔE00): the hue-angle wrap, the mean-hue cases,
// a large difference and near-neutral colours.
export const SHARMA_PAIRS = [
  [50.0, 2.6772, -79.7751, 50.0, 0.0, -82.7485, 2.0425],
  [50.0, 0.0, 0.0, 50.0, -1.0, 2.0, 2.3669],
  [50.0, 2.49, -0.001, 50.0, -2.49, 0.0009, 7.1792],
  [50.0, 2.49, -0.001, 50.0, -2.49, 0.0011, 7.2195],
  [50.0, -0.001, 2.49, 50.0, 0.0011, -2.49, 4.7461],
  [50.0, 2.5, 0.0, 73.0, 25.0, -18.0, 27.1492],
  [60.2574, -34.0099, 36.2677, 60.4626, -34.1751, 39.4387, 1.2644],
  [22.7233, 20.0904, -46.694, 23.0331, 14.973, -42.5619, 2.0373],
  [2.0776, 0.0795, -1.135, 0.9033, -0.0636, -0.5514, 0.9082],
];
