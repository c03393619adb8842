// Anchor translation unit of navmc_sim; the parts add their sources.
namespace navmc::sim {
const char* library_name() { return "navmc_sim"; }
}  // namespace navmc::sim
