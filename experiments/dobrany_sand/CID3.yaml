name: CID3
material: Dobrany sand (SW, Gs 2.65)
drainage: drained
path: triaxial_compression
omega_deg: 0.0
e0: 0.5877091284264355
p0_kPa: 200.0
sigma_3_kPa: 200.0
original: dobrany_sand_soilmodels/csv/CID-REC-3.csv (sheet of original/SoilModels-labProtocol-Sand.xlsx)
conversion: strains / 100; sigrad' -> sigma_3_kPa (nominal, held constant)
source: SoilModels.com sand and clay standard datasets (D. Masin)
citation: SoilModels.com, sand and clay standard datasets; via Masi & Einav (2024)
  CMAME 420:116698
reserved: false
columns:
- eps_a
- sigma_3_kPa
- q_kPa
- eps_v
