// The configured outputs (sections, deflections, gauges) compiled into linear
// functionals of one bridge model, with their response.csv column names.
#pragma once

#include <string>
#include <vector>

#include "brvean/bridge_model.h"

namespace brvean {

struct CompiledOutput {
  std::string column;  // moment:<name> | deflection:<name> | strain:<name> | acceleration:<name> | reaction:<name>
  ResponseFunctional functional;
};

// Every configured output's name and response.csv column, in the order
// CompileOutputs compiles them.
struct OutputColumn {
  std::string name, column;
};
std::vector<OutputColumn> OutputNames(const OutputsConfig& outputs);

// alpha, beta: the run's Rayleigh damping (C = alpha M + beta K), which the
// dynamic support reactions include; static uses may leave them 0.
std::vector<CompiledOutput> CompileOutputs(const BridgeModel& model, const OutputsConfig& outputs, double alpha = 0.0,
                                           double beta = 0.0);

// outputs.envelopes: the moment, shear and deflection functionals of every
// mesh line (the deflection at each of the line's nodes), appended after the
// configured outputs; the run keeps their running max and min only.
struct EnvelopeLayout {
  int first = -1;         // index of the first envelope output (-1: none)
  std::vector<double> x;  // each mesh line's x
  // Per envelope output: its mesh line and quantity (Envelopes' columns).
  std::vector<int> line, quantity;
};
enum EnvelopeQuantity { kEnvelopeMoment = 0, kEnvelopeShear = 1, kEnvelopeDeflection = 2 };
EnvelopeLayout AppendEnvelopeOutputs(const BridgeModel& model, std::vector<CompiledOutput>* outputs);

}  // namespace brvean
