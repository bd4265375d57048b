"""Waves: spectra, random-phase synthesis, Airy kinematics, excitation series, sea states.

Modules (units SI; circular frequency w in rad/s; spectra S(w) in m^2 s/rad):

- `spectra`: PM, Bretschneider/ISSC, JONSWAP, regular, tabulated (CSV / xarray) spectra;
  Welch estimation and peak-period estimation of records.
- `dispersion`: finite-depth wavenumber, depth factors, Miche breaking height.
- `synthesis`: `WaveComponents`, `synthesise` (random phases from a Generator),
  `regular_components`, `components_from_record`, `ramp_factor`, `harmonic_sum`.
- `excitation`: force tables F(t_k) (n_t, 3) from a hydro database, batched; ramped
  elevation and kinematics series.
- `limits`: breaking ratio and `check` (WaveError beyond the limit).
- `sampling`: `SeaStateConfig.sample(rng) -> SeaState` for domain randomisation.
- `sea`: `make_sea`, the library side of `tether-env waves`.
"""
