// Anchor translation unit; the parts add their sources.
namespace navmc::analysis {
const char* library_name() { return "navmc_analysis"; }
}  // namespace navmc::analysis
