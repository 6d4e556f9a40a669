// The yardstick for `surge run` on the reference rig (issue #8: "within twice the time of a bare MOC
// loop on the same case, process against process"): the seed's test 1 hand-written in one function
// with nothing of surge in it: no YAML, no network, no friction models, no recording beyond the
// valve head, no HDF5. Reservoir → 761 reaches at Courant 1 → end valve with the seed's 8th-power
// closure; Swamee λ frozen at the initial Reynolds number, friction explicit at the feet (the
// textbook form). Prints the largest valve head and writes the valve head series as CSV.
//   surge_bare_moc_loop [output.csv]       (scripts/benchmarks.sh times it against surge run)
#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

int main(int argc, char** argv) {
  // networks/martins2016_test1.yaml, in SI units.
  const double length = 15.22, diameter = 0.020, waveSpeed = 1250.0, roughness = 1.0e-3;
  const double viscosity = 1.040e-6, gravity = 9.806, reservoirHead = 46.14, initialFlow = 0.717e-4;
  const double closureStart = 0.269, closureEnd = 0.303, exponent = 8.0, duration = 1.0;
  const int reaches = 761;
  const double dx = length / reaches, dt = dx / waveSpeed;
  const long steps = std::lround(duration / dt);
  const double area = std::numbers::pi * diameter * diameter / 4.0;
  const double B = waveSpeed / (gravity * area);
  const double reynolds = initialFlow / area * diameter / viscosity;
  const double lambda = 0.25 / std::pow(std::log10(roughness / (3.7 * diameter) + 5.74 / std::pow(reynolds, 0.9)), 2.0);
  const double R = lambda * dx / (2.0 * gravity * diameter * area * area);  // head loss per reach / Q|Q|

  std::vector<double> H(reaches + 1), Q(reaches + 1, initialFlow), Hn(reaches + 1), Qn(reaches + 1);
  for (int i = 0; i <= reaches; ++i) H[i] = reservoirHead - i * R * initialFlow * initialFlow;
  const double valveHead0 = H[reaches];
  const long sampleEvery = std::lround(1.0e-4 / dt);
  std::vector<double> valveHead;
  valveHead.reserve(steps / sampleEvery + 2);
  valveHead.push_back(H[reaches]);
  for (long step = 1; step <= steps; ++step) {
    const double t = step * dt;
    for (int i = 1; i < reaches; ++i) {
      const double Cp = H[i - 1] + B * Q[i - 1] - R * Q[i - 1] * std::abs(Q[i - 1]);
      const double Cm = H[i + 1] - B * Q[i + 1] + R * Q[i + 1] * std::abs(Q[i + 1]);
      Qn[i] = (Cp - Cm) / (2.0 * B);
      Hn[i] = 0.5 * (Cp + Cm);
    }
    // Reservoir: H fixed, Q from the C− characteristic.
    Hn[0] = reservoirHead;
    Qn[0] = (reservoirHead - (H[1] - B * Q[1] + R * Q[1] * std::abs(Q[1]))) / B;
    // Valve: Q = ξ Q0 √(H/H0) with H = Cp − B Q.
    const double s = t <= closureStart ? 0.0 : std::fmin(1.0, (t - closureStart) / (closureEnd - closureStart));
    const double opening = 1.0 - std::pow(s, exponent);
    const double Cp = H[reaches - 1] + B * Q[reaches - 1] - R * Q[reaches - 1] * std::abs(Q[reaches - 1]);
    const double k2 = opening * opening * initialFlow * initialFlow / valveHead0;
    Qn[reaches] = Cp > 0.0 ? 0.5 * (-k2 * B + std::sqrt(k2 * k2 * B * B + 4.0 * k2 * Cp)) : 0.0;
    Hn[reaches] = Cp - B * Qn[reaches];
    H.swap(Hn);
    Q.swap(Qn);
    if (step % sampleEvery == 0) valveHead.push_back(H[reaches]);
  }
  double largest = 0.0;
  for (double head : valveHead) largest = std::fmax(largest, head);
  std::printf("bare MOC loop: %ld steps x %d points, largest valve head %.6f m\n", steps, reaches + 1, largest);
  if (argc > 1) {
    std::FILE* file = std::fopen(argv[1], "w");
    if (!file) return 1;
    std::fprintf(file, "time_s,valve_head_m\n");
    for (std::size_t k = 0; k < valveHead.size(); ++k) std::fprintf(file, "%.6e,%.17g\n", k * sampleEvery * dt, valveHead[k]);
    std::fclose(file);
  }
  return 0;
}
