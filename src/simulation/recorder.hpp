// Records what the network file asked for: node heads and pipe-end values at the sampling interval,
// probes, profiles and envelopes. Nothing else is stored. Series are buffered in fixed-size blocks
// and handed to a RecordingSink (memory by default, results.h5 when streaming), so the recorder's
// own memory is proportional to the network, not to the number of steps.
#pragma once

#include <memory>
#include <vector>

#include "segment/pipe_segment.hpp"
#include "surge/end_relation.hpp"
#include "surge/recording_sink.hpp"
#include "surge/simulation.hpp"
#include "util/cache_aligned_array.hpp"

namespace surge {

// The in-memory sink: appends every block to the series of a Recording.
class MemoryRecordingSink final : public RecordingSink {
 public:
  explicit MemoryRecordingSink(Recording& recording) : recording_(recording) {}
  void appendSamples(const SampleBlock& block) override;
  void appendProfile(const ProfileBlock& block) override;

 private:
  Recording& recording_;
};

// Hands the series of a complete in-memory Recording to `sink` in blocks of its *RowsPerBlock rows,
// as a run streaming to that sink would have (used to write results.h5 after an in-memory run).
void replayRecording(const Recording& recording, RecordingSink& sink);

// For every sample series (SampleBlock's order), the series whose values it has by construction:
// itself, except for a pipe end's head, which is the head of the node it meets, or for the downstream
// side of an inline valve that valve's downstream-head series. Every node solve sets the heads of the
// pipe ends that meet at a node to the node's head and every segment takes them as its end heads
// (linearHeadProfile makes it so at t = 0 too); tested bit for bit at every step
// (ShippedNetwork.PipeEndHeadsAreTheirNodesHeadsAtEveryStep). The recorder stores each source once,
// and results.h5 makes the others hard links to their source's dataset.
std::vector<std::size_t> sampleSeriesSources(const NetworkDefinition& network, const Recording& recording);

// What a Recorder for `network` and `plan` will record, with every series still empty: strides,
// probes, profiles, envelopes, inline valves, rows per block and the planned rows (the layout of
// results.h5, which can so be made before the run is set up).
Recording recordingLayout(const NetworkDefinition& network, const TimeStepPlan& plan);

// Columns [begin, end) of a whole staged group (Recorder::stagedRowsPerGroup() rows, [row][column]
// in `stage`, `columnCount` a row) into their columns, one aligned 64-byte line each from
// `firstRowOfColumns` (column s at s · stride), with non-temporal stores where the target has
// them (SSE2); the caller fences them (tests/unit/recorder_streaming_test.cpp).
void streamStagedGroup(const double* stage, std::size_t columnCount, std::size_t begin, std::size_t end,
                       double* firstRowOfColumns, std::size_t stride);

class Recorder {
 public:
  Recorder(const NetworkDefinition& network, const TimeStepPlan& plan);
  // Called after every step (and once for the initial state, step 0).
  // The last step is always sampled, so series end at the end of the run. Full blocks are handed on
  // as they fill; the last, partial one by flush() or recording(), after the stepping.
  void record(long step, double time, const std::vector<double>& nodeHead,
              const std::vector<std::unique_ptr<PipeSegment>>& segments);
  // record() in parts, for the stepping (docs/performance.md §Threads); record() is prepare,
  // recordNodes over all nodes, recordPipes and the pipe ends (from the segments) over all pipes,
  // and finishStep, in that order; a step takes its pipe ends from its node solves (recordPipeEnds).
  // prepare: one thread, before any part of the step (hands a full block on when the step's row
  // needs its space). recordNodes, recordPipes, recordPipeEnds: any threads at once on disjoint
  // ranges (extremes, envelopes, profiles; the step's row of each node and pipe); a thread that
  // calls recordPipeEnds for a step calls recordNodes (its range may be empty) after it and before
  // the step's barrier, since that fences the rows recordPipeEnds streamed (below). finishStep: one thread, after all parts (the
  // time, probes and inline valves; counts the row). A step whose finishStep is not called (the run
  // stopped) is not in the series; its values may be in the extremes and envelopes.
  void prepare(long step);
  void recordNodes(long step, double time, const std::vector<double>& nodeHead, int begin, int end);
  void recordPipes(long step, double time, const std::vector<std::unique_ptr<PipeSegment>>& segments, int begin, int end);
  // The step's end flows of pipes [begin, end) from the node solves' end states (EndState per pipe
  // end, 2·pipe and 2·pipe + 1: each segment's start flow is −inflow and its end flow inflow, bit
  // for bit), after those pipes advanced; the same rules as recordPipes (any threads at once on
  // disjoint ranges, recordNodes after it before the step's barrier).
  void recordPipeEnds(long step, const EndState* endStates, int begin, int end);
  void finishStep(long step, double time, const std::vector<std::unique_ptr<PipeSegment>>& segments);
  // Lets each segment that can keep its pipe's envelope inside its own step (PipeSegment::
  // trackEnvelope); the others are updated by recordPipes. Call once, after recording step 0.
  void attachEnvelopes(const std::vector<std::unique_ptr<PipeSegment>>& segments);
  // Hands the buffered rows on to the sink.
  void flush();
  // Buffered rows go to `sink` from now on, with the rows memory received so far (at most one block;
  // logic_error otherwise, or when already streaming).
  void streamTo(RecordingSink& sink);
  // The buffered rows are handed on first (in memory mode at any time, to a streaming sink once the
  // last step is recorded), so the recording, and a streamed file after the run, are complete.
  const Recording& recording();
  long sampleStride() const { return recording_.sampleStride; }
  std::size_t bufferedBytes() const;
  // Rows staged before they move into the columns together (below).
  static constexpr std::size_t stagedRowsPerGroup() { return kStagedRows; }
  // A block of sample columns at least this large is written with non-temporal stores (below): it
  // is larger than the L2 caches of the machines measured (2–4 MB a core), so it would not stay in
  // cache until it is flushed anyway. Smaller blocks (the reference rig's is 60 KB) stay in cache
  // and are written with ordinary stores.
  static constexpr std::size_t kSmallestStreamedBlockBytes = std::size_t{4} << 20;
  // Whether a recorder of `layout` (recordingLayout) writes its sample blocks so, where the target
  // has non-temporal stores: its stored columns (a pipe end's head shares its node's) at its rows
  // per block, rounded up to whole staged groups, against kSmallestStreamedBlockBytes.
  static bool streamsColumnsOf(const Recording& layout);

 private:
  Recording recording_;
  MemoryRecordingSink memory_{recording_};
  RecordingSink* sink_ = &memory_;
  bool handedOn_ = false;  // a block already went to the sink
  long lastStep_ = 0;
  // The sample series (SampleBlock's order) and the columns stored for them. Every node solve sets
  // the heads of the pipe ends that meet at a node to the node's head, and every segment takes them
  // as its end heads (linearHeadProfile makes it so at t = 0 too), so each pipe end's head series is
  // its node's head column, or for the downstream side of an inline valve that valve's own
  // downstream-head column: stored once, the row of a step is 1 + nodes + 2·pipes + … values, not
  // 1 + nodes + 4·pipes + … (26 000 against 46 000 on the 10 226-pipe grid, whose every-step
  // recording is bound by the bytes it moves; docs/performance.md §Output). Columns: time, the node
  // heads, each pipe's flowStart and flowEnd, then the probes and inline valves as in SampleBlock.
  // Tested bit for bit against the segments' own end heads at every step
  // (ShippedNetwork.PipeEndHeadsAreTheirNodesHeadsAtEveryStep, tests/verification/shipped_networks_test.cpp).
  std::size_t columnCount_ = 0;
  // [series] → column; shared with every storage (SampleStorage::columns), so that a block a sink
  // keeps stays whole after the recorder is gone.
  std::shared_ptr<const std::vector<std::size_t>> columnOfSeries_;
  // The block being filled: [column][columnStride_], SampleBlock's layout (rowCapacity =
  // columnStride_, columns = columnOfSeries_), from samples_, the first 64-byte boundary of
  // sampleStorage_->values (a storage never grows). A full block goes to the sink with its storage
  // (RecordingSink::takeSamples), which returns the one to fill next: the same, when the sink read
  // the block during the call; when it writes the block on a thread of its own, the other of two
  // storages, so that the run goes on stepping while the block is written (and while results.h5 is
  // still being created: the 10 226-pipe grid's first block fills before that, docs/performance.md
  // §Output). The second storage is made only when the sink keeps blocks and the run is longer
  // than one: when the sink starts (streamTo), so that no step waits for its memory.
  std::shared_ptr<SampleStorage> sampleStorage_, spareSampleStorage_;
  std::size_t sampleStoragesMade_ = 0;
  double* samples_ = nullptr;
  void useSampleStorage(std::shared_ptr<SampleStorage> storage);
  std::shared_ptr<SampleStorage> newSampleStorage();
  // Doubles from one series' column to the next: the rows of a block rounded up to whole 64-byte
  // lines, so that each group of kStagedRows rows of a series is one aligned line.
  std::size_t columnStride_ = 0;
  std::size_t sampleRows_ = 0;
  // A sample row is written whole into stage_, [row % kStagedRows][column], and every kStagedRows
  // rows each column's values move into its column of samples_ together: a row written straight
  // into the columns touched one cache line per column, 26 000 a step on a 10 000-pipe network.
  // Each part of a step moves the columns it wrote (recordNodes, recordPipeEnds, finishStep), so the
  // threaded stepping moves them in parallel; a flush first moves the rows of a group it cuts short.
  //
  // When the block is far larger than any cache (streamsColumns_), a whole group is written to each
  // column with non-temporal stores: one full line each, so the processor neither reads the line
  // from memory before writing it (each group wrote 46 000 lines scattered over the block, every one
  // a cache miss) nor keeps it in cache. Such stores are weakly ordered: the parts that move a group
  // (recordNodes, finishStep) end with a store fence, before the step's barrier or the flush reads
  // the block.
  static constexpr std::size_t kStagedRows = 8;
  bool streamsColumns_ = false;
  std::vector<double> stage_;
  std::size_t stagedFrom_ = 0;  // rows of the block before this one are in samples_ already
  double* stagedRow() { return stage_.data() + (sampleRows_ % kStagedRows) * columnCount_; }
  std::size_t firstPipeColumn() const { return 1 + recording_.nodeHead.size(); }
  std::size_t firstProbeColumn() const { return firstPipeColumn() + 2 * recording_.pipeEnds.size(); }
  bool completesStagedRows() const { return sampleRows_ % kStagedRows == kStagedRows - 1; }
  void moveStagedRows(std::size_t begin, std::size_t end);  // columns [begin, end) of the group this row completes
  void moveStagedRows(std::size_t begin, std::size_t end, std::size_t firstRow, std::size_t endRow);
  void moveUnfinishedStagedRows();
  // recordPipeEnds from the segments' own end flows (step 0, before any node solve).
  void recordPipeEndsOf(long step, const std::vector<std::unique_ptr<PipeSegment>>& segments, int begin, int end);
  // Both: pipe p's flowStart and flowEnd, endFlows(p, their two places in the staged row), then the
  // columns of a completed group moved.
  template <class EndFlows>
  void writePipeEnds(long step, int begin, int end, EndFlows&& endFlows);
  bool finished_ = false;  // the last step has been recorded
  struct ProfileBuffer {
    std::vector<double> time, head, flow;  // [row], [row][point], [row][point]
  };
  std::vector<ProfileBuffer> profileBuffers_;  // [profile]
  std::size_t profileRows_ = 0;  // all profiles share one stride, so one row count
  // The profiles and envelopes of pipe p: profileOfPipe_[profileStart_[p] … profileStart_[p + 1]),
  // likewise for envelopes, so that recordPipes finds those of its range without a search.
  std::vector<int> profileStart_, profileOfPipe_, envelopeStart_, envelopeOfPipe_;
  // The envelopes' running extremes while the run steps: envelope k's highest values start at
  // envelopeBase() + envelopeOffset_[k] and its lowest values a padded length after. Each region
  // starts on a 64-byte boundary, so that the update's vector stores take whole cache lines (the
  // Recording's own vectors are wherever malloc put them: their split stores made the update 2.3×
  // slower, 18 % of the reference run). An envelope that recordPipes updates, from point 0, starts
  // at its region's start; one that its segment tracks starts up to kTrackedEnvelopeShift doubles
  // in, so that the point its segment's vector stores start from begins a line (attachEnvelopes).
  // Copied to the Recording whenever it is read.
  std::vector<double> envelopeStorage_;
  static constexpr std::size_t kTrackedEnvelopeShift = kDoublesPerCacheLine - 1;
  std::vector<std::size_t> envelopeOffset_, envelopePadded_;  // [envelope], in doubles: where highest starts
  std::vector<char> envelopeInSegment_;  // [envelope]: its segment updates it (attachEnvelopes)
  bool envelopesAttached_ = false;
  double* envelopeBase();
  void copyEnvelopesToRecording();
  // Whether `step` records a sample row (a profile row): decided once by prepare() for the step it
  // prepares, since the parts of every step ask again and an integer remainder costs as much as the
  // rest of the recording of a one-pipe network (11 % of the reference rig sampled every step).
  long preparedStep_ = -1;
  bool preparedSamples_ = false, preparedProfiles_ = false;
  bool samplesNow(long step) const { return step == preparedStep_ ? preparedSamples_ : samplesAt(step); }
  bool profilesNow(long step) const { return step == preparedStep_ ? preparedProfiles_ : profilesAt(step); }
  bool samplesAt(long step) const { return step % recording_.sampleStride == 0 || step == lastStep_; }
  bool profilesAt(long step) const {
    return !recording_.profiles.empty() && (step % recording_.profiles.front().stride == 0 || step == lastStep_);
  }
  void flushSamples();
  void flushProfiles();
  void takeBackFromMemory();
};

}  // namespace surge
