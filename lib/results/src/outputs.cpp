#include "fingering/results/outputs.hpp"

#include "fingering/core/atomic_file.hpp"

namespace fingering::results {

void write_results(const OutputPaths& paths,
                   const Provenance& provenance,
                   const InterfaceHistory& history,
                   const growth::InterfaceAnalysis& analysis,
                   const growth::AnalysisOptions& options,
                   const ExtraGroups& extra,
                   const nlohmann::json& summary_extra) {
  const Provenance stamped = stamped_provenance(provenance);
  nlohmann::json summary = analysis_summary(analysis, options);
  summary.update(summary_extra);
  summary["provenance"] = provenance_json(stamped);
  {
    H5Writer writer(paths.results);
    const Group root = writer.root();
    write_provenance(root, stamped);
    const Group interface = write_interface(root, history);
    write_analysis(root, analysis, options);
    if (extra) extra(root, interface);
    root.attr("summary_json", summary.dump());
    writer.commit();
  }
  if (!paths.summary.empty()) write_text_atomically(paths.summary, summary.dump(2) + "\n");
}

}  // namespace fingering::results
