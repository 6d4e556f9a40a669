// Where recorded series go while a run is stepping: the recorder fills fixed-size buffers and hands
// them to a sink one block at a time (one call per block, never per node). The in-memory Recording
// is one sink; results.h5 streamed during the run (include/surge/results_writer.hpp) is another.
#pragma once

#include <cstddef>
#include <memory>
#include <vector>

namespace surge {

// `rows` consecutive samples of every time series, column by column: series s holds its rows at
// values + column(s)·rowCapacity, where column(s) is s, or columns[s] when the block stores one
// column for several series (the recorder stores each pipe end's head as the column of the node's
// head that it equals, recorder.hpp). rowCapacity is a stride, at least `rows` and possibly more
// than the rows a block ever holds (the recorder pads its columns to whole cache lines). Read the
// series through series(s) and the accessors below, never by offsets. A pipe end's head must equal
// its source series (sampleSeriesSources, simulation/recorder.hpp): results.h5 writes only the
// sources and makes the pipe ends' heads hard links to them. The series are, in order:
// time (s); the head of every node (m); per pipe flowStart, flowEnd (m³/s), headStart, headEnd (m); per probe head (m), flow (m³/s); per inline
// valve (Recording::inlineValves) the downstream-side head (m) and the flow through it (m³/s).
struct SampleBlock {
  std::size_t rows = 0;
  std::size_t rowCapacity = 0;
  std::size_t nodes = 0, pipes = 0, probes = 0, inlineValves = 0;
  const double* values = nullptr;
  const std::size_t* columns = nullptr;  // [series] → stored column, or null: series s is column s

  enum PipeEnd { flowStart = 0, flowEnd = 1, headStart = 2, headEnd = 3 };
  enum ProbeValue { probeHead = 0, probeFlow = 1 };
  enum InlineValveValue { valveHeadDownstream = 0, valveFlow = 1 };
  const double* series(std::size_t s) const { return values + (columns ? columns[s] : s) * rowCapacity; }
  const double* time() const { return series(0); }
  const double* nodeHead(std::size_t node) const { return series(1 + node); }
  const double* pipeEnd(std::size_t pipe, PipeEnd which) const { return series(1 + nodes + 4 * pipe + which); }
  const double* probe(std::size_t index, ProbeValue which) const {
    return series(1 + nodes + 4 * pipes + 2 * index + which);
  }
  const double* inlineValve(std::size_t index, InlineValveValue which) const {
    return series(1 + nodes + 4 * pipes + 2 * probes + 2 * index + which);
  }
  static std::size_t seriesCount(std::size_t nodes, std::size_t pipes, std::size_t probes, std::size_t inlineValves) {
    return 1 + nodes + 4 * pipes + 2 * probes + 2 * inlineValves;
  }
};

// `rows` consecutive profile samples of one pipe: times (s) and, row-major [row][point], the head
// (m) and flow (m³/s) at its `points` grid points, the layout of /pipes/<pipe>/profile/{head,flow}.
struct ProfileBlock {
  std::size_t profile = 0;  // index into Recording::profiles
  std::size_t rows = 0;
  std::size_t points = 0;
  const double* time = nullptr;
  const double* head = nullptr;
  const double* flow = nullptr;
};

// The memory a block of samples lies in (SampleBlock::values and ::columns): owned by the recorder,
// or by a sink that keeps the block after the call (RecordingSink::takeSamples) until it is written.
struct SampleStorage {
  std::vector<double> values;                               // SampleBlock::values: its first 64-byte line
  std::shared_ptr<const std::vector<std::size_t>> columns;  // SampleBlock::columns, the same in every block
};

class RecordingSink {
 public:
  virtual ~RecordingSink() = default;
  // `block` is valid only during the call.
  virtual void appendSamples(const SampleBlock& block) = 0;
  virtual void appendProfile(const ProfileBlock& block) = 0;
  // The recorder hands its full blocks on through this, with the storage `block` lies in, and fills
  // the storage returned next. The default reads the block during the call and returns the same
  // storage. A sink that writes the block later (results.h5 on a thread of its own) keeps the storage
  // meanwhile and returns another: one it has written, or null, for the recorder to make a second,
  // when it holds no other. So at most two storages exist (double buffering: the run fills one while
  // the other is written), and the call waits when the sink holds both.
  virtual std::shared_ptr<SampleStorage> takeSamples(const SampleBlock& block, std::shared_ptr<SampleStorage> storage) {
    appendSamples(block);
    return storage;
  }
  // Whether takeSamples keeps blocks (and so may return null): the recorder of a run longer than
  // one block then makes its second storage before the first step, not in the middle of the run.
  virtual bool keepsSampleBlocks() const { return false; }
};

}  // namespace surge
