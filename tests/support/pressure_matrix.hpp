#pragma once
// A pressure-correction-like 5-point matrix for the pressure factor tests and benchmarks: from a per-cell
// conductance g (the shape of eps^2 / a_f: small in a dense bed, large in bubbles), the coupling of two
// neighbours is -k with k their harmonic mean, the diagonal the sum of the couplings plus a Dirichlet part
// 2 g on the top row (p' = 0 on the outlet face). Symmetric positive definite, an M-matrix. Layout as
// SimpleSolver's: cell c = i + nx j, east[c] couples c to c + 1, north[c] couples c to c + nx.
#include <vector>

namespace hotbed::test {

inline void assemble_pressure_matrix(int nx, int ny, const std::vector<double>& g, std::vector<double>& diag,
                                     std::vector<double>& east, std::vector<double>& north) {
    const std::size_t n = std::size_t(nx) * ny;
    diag.assign(n, 0.0);
    east.assign(n, 0.0);
    north.assign(n, 0.0);
    auto face = [&](int a, int b) { return 2.0 / (1.0 / g[a] + 1.0 / g[b]); };
    for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i) {
            const int c = i + nx * j;
            if (i + 1 < nx) {
                const double k = face(c, c + 1);
                east[c] = -k;
                diag[c] += k;
                diag[c + 1] += k;
            }
            if (j + 1 < ny) {
                const double k = face(c, c + nx);
                north[c] = -k;
                diag[c] += k;
                diag[c + nx] += k;
            } else {
                diag[c] += 2.0 * g[c];  // the outlet
            }
        }
}

}  // namespace hotbed::test
