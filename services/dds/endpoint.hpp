#pragma once
/// Typed writer and reader for swarmtwin's topics: the topic name and QoS come from the type
/// (TopicTraits), every vendor call is checked, and every wait is bounded.

#include "services/common/error.hpp"
#include "services/dds/check.hpp"
#include "services/dds/participant.hpp"
#include "services/dds/qos.hpp"
#include "services/dds/topic_traits.hpp"

#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/core/LoanableSequence.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/topic/ContentFilteredTopic.hpp>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <functional>
#include <mutex>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace swarmtwin::dds {

namespace detail {
/// Counts matches and wakes waiters; used by both endpoint kinds. Set runs on Fast DDS's threads
/// and notifies under the lock, and the destructor takes the lock once: a middleware thread still
/// inside Set when its endpoint is deleted finishes before the condition variable goes
/// (ThreadSanitizer saw the notify after the unlock race with the destructor, twin_sim_test).
class MatchWaiter {
 public:
  MatchWaiter() = default;
  MatchWaiter(const MatchWaiter&) = delete;
  MatchWaiter& operator=(const MatchWaiter&) = delete;
  ~MatchWaiter() { std::lock_guard lock(mutex_); }

  void Set(int count) {
    std::lock_guard lock(mutex_);
    count_ = count;
    cv_.notify_all();
  }
  bool WaitFor(int at_least, std::chrono::milliseconds timeout) {
    std::unique_lock lock(mutex_);
    return cv_.wait_for(lock, timeout, [&] { return count_ >= at_least; });
  }
  int count() const {
    std::lock_guard lock(mutex_);
    return count_;
  }

 private:
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  int count_{0};
};

std::string TopicLabel(TopicId topic);
}  // namespace detail

/// The incarnation of the process that wrote a sample: a 64-bit FNV-1a hash of its writer's GUID
/// prefix (one per participant, so a robot's samples, states and reports share it, and a
/// restarted robot gets a new one). Never 0, which records use for "unknown". IncarnationOfPrefix
/// is the same of the prefix's 12 octets (e.g. parsed from a recording's writer_guid).
inline std::uint64_t IncarnationOfPrefix(std::span<const std::uint8_t, 12> guid_prefix) {
  std::uint64_t hash = 14695981039346656037ULL;
  for (const auto octet : guid_prefix) hash = (hash ^ octet) * 1099511628211ULL;
  return hash == 0 ? 1 : hash;
}
inline std::uint64_t IncarnationOf(const eprosima::fastdds::dds::SampleInfo& info) {
  return IncarnationOfPrefix(info.sample_identity.writer_guid().guidPrefix.value);
}

/// Wakes a thread of ours when any of the readers that share it has data: Fast DDS's listener
/// thread only bumps a counter, it never runs our code or waits on our locks. Thread-safe.
class DataSignal {
 public:
  DataSignal() = default;
  DataSignal(const DataSignal&) = delete;
  DataSignal& operator=(const DataSignal&) = delete;
  /// Notify runs on Fast DDS's threads: it notifies under the lock, and the destructor takes the
  /// lock once, so that a listener still inside Notify finishes first (as MatchWaiter).
  ~DataSignal() { std::lock_guard lock(mutex_); }

  void Notify() {
    std::lock_guard lock(mutex_);
    ++count_;
    cv_.notify_all();
  }
  /// Also wakes Wait, for shutdown.
  void Stop() {
    std::lock_guard lock(mutex_);
    stopped_ = true;
    cv_.notify_all();
  }
  /// Waits until Notify() was called since the previous Wait returned, Stop() was called, or the
  /// timeout passed. Returns false once stopped.
  bool Wait(std::chrono::milliseconds timeout) {
    std::unique_lock lock(mutex_);
    cv_.wait_for(lock, timeout, [&] { return count_ != seen_ || stopped_; });
    seen_ = count_;
    return !stopped_;
  }

 private:
  std::mutex mutex_;
  std::condition_variable cv_;
  std::uint64_t count_{0};
  std::uint64_t seen_{0};
  bool stopped_{false};
};

/// T's generated type support, plus: a payload that fails to deserialize (a sequence length
/// beyond its bound, data cut short) is counted and leaves a default-constructed T. Fast DDS 2.9.1
/// still hands such a sample to take(), holding whatever an earlier sample left in the reused
/// buffer, so without this a garbled batch could replay another robot's samples under its id.
template <typename T>
class CheckedType final : public TopicTraits<T>::PubSubType {
 public:
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override {
    if (TopicTraits<T>::PubSubType::deserialize(payload, data)) return true;
    *static_cast<T*>(data) = T();
    ++failures_;
    return false;
  }
  /// Failures of every CheckedType<T> of this process: whichever endpoint registered the type
  /// first, its instance decodes for the participant's every reader of T.
  static std::uint64_t failures() { return failures_.load(); }

 private:
  static inline std::atomic<std::uint64_t> failures_{0};
};

/// Writes samples of T on its topic. Thread-safe (Fast DDS writers are).
template <typename T>
class Writer final : private eprosima::fastdds::dds::DataWriterListener {
 public:
  explicit Writer(Participant& participant)
      : Writer(participant, WriterQos(TopicTraits<T>::kTopic)) {}
  Writer(Participant& participant, const eprosima::fastdds::dds::DataWriterQos& qos)
      : participant_(participant), type_(new CheckedType<T>()) {
    const std::string name(TopicName(TopicTraits<T>::kTopic));
    auto* topic = participant.TopicFor(name, type_);
    writer_ = CheckCreated(participant.PublisherFor(TopicTraits<T>::kTopic)->create_datawriter(
                               topic, qos, this, eprosima::fastdds::dds::StatusMask::all()),
                           "create_datawriter(" + name + ")");
  }
  ~Writer() override {
    if (participant_.PublisherFor(TopicTraits<T>::kTopic)->delete_datawriter(writer_) !=
        eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
      std::fprintf(stderr, "swarmtwin: delete_datawriter failed\n");
    }
  }
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  /// @throws swarmtwin::Error (kMiddleware) if Fast DDS refuses the sample.
  void Write(const T& sample) {
    if (!writer_->write(const_cast<T*>(&sample))) {
      throw Error(ErrorCode::kMiddleware, "write(" + detail::TopicLabel(TopicTraits<T>::kTopic) +
                                              ") failed: the writer refused the sample");
    }
  }
  /// True when every matched reliable reader acknowledged everything written so far.
  bool WaitForAcknowledgments(std::chrono::milliseconds timeout) {
    const auto code = writer_->wait_for_acknowledgments(ToDuration(timeout));
    if (code == eprosima::fastrtps::types::ReturnCode_t::RETCODE_TIMEOUT) return false;
    CheckDds(code, "wait_for_acknowledgments(" + detail::TopicLabel(TopicTraits<T>::kTopic) + ")");
    return true;
  }
  /// True once at least n readers matched within the timeout.
  bool WaitForMatch(std::size_t n, std::chrono::milliseconds timeout) {
    return matches_.WaitFor(static_cast<int>(n), timeout);
  }
  int matched() const { return matches_.count(); }
  eprosima::fastdds::dds::DataWriter* get() const { return writer_; }

 private:
  static eprosima::fastrtps::Duration_t ToDuration(std::chrono::milliseconds ms) {
    return eprosima::fastrtps::Duration_t(static_cast<int32_t>(ms.count() / 1000),
                                          static_cast<uint32_t>((ms.count() % 1000) * 1'000'000));
  }
  void on_publication_matched(eprosima::fastdds::dds::DataWriter*,
                              const eprosima::fastdds::dds::PublicationMatchedStatus& info) override {
    matches_.Set(info.current_count);
  }

  Participant& participant_;
  eprosima::fastdds::dds::TypeSupport type_;
  eprosima::fastdds::dds::DataWriter* writer_{nullptr};
  detail::MatchWaiter matches_;
};

/// What a reader's middleware dropped or could not match, from Fast DDS's status callbacks: a
/// sample lost in transit or refused for a resource limit (e.g. beyond the instance limit), and
/// writers that can never match (incompatible QoS or data representation). Without these an
/// operator would see nothing at all.
struct ReaderDrops {
  std::uint64_t samples_lost{0};
  std::uint64_t samples_rejected{0};
  std::uint64_t incompatible_writers{0};
  ReaderDrops& operator+=(const ReaderDrops& other) {
    samples_lost += other.samples_lost;
    samples_rejected += other.samples_rejected;
    incompatible_writers += other.incompatible_writers;
    return *this;
  }
};

/// A content filter for a reader: Reader's constructor puts it on a content-filtered topic of its
/// topic (e.g. QueryClient's replies, services/dds/reply_filter.hpp).
struct ContentFilter {
  std::string topic_name;  ///< the filtered topic's own name, unique within its participant
  std::string class_name;  ///< a filter class registered on the participant
  std::string expression;
  std::vector<std::string> parameters;
};

/// Reads samples of T from its topic. Either pass a callback (called from a middleware thread for
/// each valid sample; exceptions are caught, logged and counted), or a DataSignal and call
/// TakeEach() from a thread of your own when it fires (the reader's history is then the queue, and
/// reliable flow control the backpressure), or call Take()/WaitForData().
template <typename T>
class Reader final : private eprosima::fastdds::dds::DataReaderListener {
 public:
  using Callback = std::function<void(const T&, const eprosima::fastdds::dds::SampleInfo&)>;

  explicit Reader(Participant& participant, Callback callback = {})
      : Reader(participant, ReaderQos(TopicTraits<T>::kTopic), std::move(callback)) {}
  Reader(Participant& participant, const eprosima::fastdds::dds::DataReaderQos& qos,
         Callback callback, DataSignal* signal = nullptr)
      : Reader(participant, qos, std::nullopt, std::move(callback), signal) {}
  /// A reader of the samples that pass `filter` (of every sample without one).
  /// @throws swarmtwin::Error (kMiddleware) if the participant refuses the filter (e.g. its class
  /// is not registered, or the filter refuses the expression or parameters).
  Reader(Participant& participant, const eprosima::fastdds::dds::DataReaderQos& qos,
         const std::optional<ContentFilter>& filter, Callback callback)
      : Reader(participant, qos, filter, std::move(callback), nullptr) {}
  ~Reader() override {
    // Stop callbacks before the members they use go away.
    reader_->set_listener(nullptr);
    if (participant_.SubscriberFor(TopicTraits<T>::kTopic)->delete_datareader(reader_) !=
        eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
      std::fprintf(stderr, "swarmtwin: delete_datareader failed\n");
    }
    if (filtered_topic_ != nullptr && participant_.get()->delete_contentfilteredtopic(filtered_topic_) !=
                                          eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
      std::fprintf(stderr, "swarmtwin: delete_contentfilteredtopic failed\n");
    }
    // A listener still inside on_data_available's locked part finishes before data_mutex_ goes.
    std::lock_guard lock(data_mutex_);
  }
  /// A reader whose data wakes `signal` (which must outlive it); take with TakeEach.
  Reader(Participant& participant, const eprosima::fastdds::dds::DataReaderQos& qos,
         DataSignal& signal)
      : Reader(participant, qos, Callback{}, &signal) {}
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;

  /// Takes up to max_samples valid samples available now and calls fn(sample, info) for each on
  /// the calling thread, oldest first; returns how many. An exception from fn is caught, logged
  /// and counted (callback_failures), and the remaining samples are still delivered.
  template <typename Fn>
  std::size_t TakeEach(Fn&& fn, std::int32_t max_samples) {
    eprosima::fastdds::dds::LoanableSequence<T> samples;
    eprosima::fastdds::dds::SampleInfoSeq infos;
    const auto code = reader_->take(samples, infos, max_samples);
    if (code == eprosima::fastrtps::types::ReturnCode_t::RETCODE_NO_DATA) return 0;
    CheckDds(code, "take(" + detail::TopicLabel(TopicTraits<T>::kTopic) + ")");
    std::size_t taken = 0;
    for (eprosima::fastdds::dds::LoanableCollection::size_type i = 0; i < infos.length(); ++i) {
      if (!infos[i].valid_data) continue;
      ++taken;
      Deliver([&] { fn(samples[i], infos[i]); });
    }
    reader_->return_loan(samples, infos);
    return taken;
  }

  /// Every valid sample available now, oldest first.
  std::vector<T> Take() {
    std::vector<T> out;
    T sample;
    eprosima::fastdds::dds::SampleInfo info;
    while (true) {
      const auto code = reader_->take_next_sample(&sample, &info);
      if (code == eprosima::fastrtps::types::ReturnCode_t::RETCODE_NO_DATA) break;
      CheckDds(code, "take_next_sample(" + detail::TopicLabel(TopicTraits<T>::kTopic) + ")");
      if (info.valid_data) out.push_back(sample);
    }
    return out;
  }
  /// Waits until data is available or the timeout passes; true if data is available.
  bool WaitForData(std::chrono::milliseconds timeout) {
    // Never call into the reader while holding data_mutex_: Fast DDS holds the reader's own
    // lock while it calls on_data_available, which takes data_mutex_ (lock order inversion).
    std::uint64_t seen = 0;
    {
      std::lock_guard lock(data_mutex_);
      seen = notifications_;
    }
    if (reader_->get_unread_count() > 0) return true;
    std::unique_lock lock(data_mutex_);
    return data_cv_.wait_for(lock, timeout, [&] { return notifications_ != seen; });
  }
  bool WaitForMatch(std::size_t n, std::chrono::milliseconds timeout) {
    return matches_.WaitFor(static_cast<int>(n), timeout);
  }
  int matched() const { return matches_.count(); }
  std::uint64_t callback_failures() const { return callback_failures_; }
  /// samples_lost includes the payloads that failed to deserialize.
  ReaderDrops drops() const {
    return {samples_lost_.load() + CheckedType<T>::failures(), samples_rejected_.load(),
            incompatible_writers_.load()};
  }
  eprosima::fastdds::dds::DataReader* get() const { return reader_; }

 private:
  Reader(Participant& participant, const eprosima::fastdds::dds::DataReaderQos& qos,
         const std::optional<ContentFilter>& filter, Callback callback, DataSignal* signal)
      : participant_(participant),
        type_(new CheckedType<T>()),
        callback_(std::move(callback)),
        signal_(signal) {
    const std::string name(TopicName(TopicTraits<T>::kTopic));
    auto* related = participant.TopicFor(name, type_);
    eprosima::fastdds::dds::TopicDescription* topic = related;
    if (filter) {
      filtered_topic_ = CheckCreated(
          participant.get()->create_contentfilteredtopic(filter->topic_name, related, filter->expression,
                                                         filter->parameters,
                                                         filter->class_name.c_str()),
          "create_contentfilteredtopic(" + filter->topic_name + ", class " + filter->class_name + ", \"" +
              filter->expression + "\")");
      topic = filtered_topic_;
    }
    reader_ = CheckCreated(participant.SubscriberFor(TopicTraits<T>::kTopic)->create_datareader(
                               topic, qos, this, eprosima::fastdds::dds::StatusMask::all()),
                           "create_datareader(" + name + ")");
  }

  template <typename Body>
  void Deliver(Body&& body) {
    try {
      body();
    } catch (const std::exception& e) {  // nothing may escape into middleware threads
      ++callback_failures_;
      std::fprintf(stderr, "swarmtwin: handler for %s failed: %s\n",
                   detail::TopicLabel(TopicTraits<T>::kTopic).c_str(), e.what());
    } catch (...) {
      ++callback_failures_;
      std::fprintf(stderr, "swarmtwin: handler for %s failed with a non-standard exception\n",
                   detail::TopicLabel(TopicTraits<T>::kTopic).c_str());
    }
  }

  void on_data_available(eprosima::fastdds::dds::DataReader* reader) override {
    if (signal_ != nullptr) {
      signal_->Notify();
      return;
    }
    if (!callback_) {
      // Under the lock, as MatchWaiter::Set: the waiter may delete this reader right after.
      std::lock_guard lock(data_mutex_);
      ++notifications_;
      data_cv_.notify_all();
      return;
    }
    // Take everything available in one call (one per sample costs a lock round trip each).
    eprosima::fastdds::dds::LoanableSequence<T> samples;
    eprosima::fastdds::dds::SampleInfoSeq infos;
    while (reader->take(samples, infos) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
      for (eprosima::fastdds::dds::LoanableCollection::size_type i = 0; i < infos.length(); ++i) {
        if (!infos[i].valid_data) continue;
        Deliver([&] { callback_(samples[i], infos[i]); });
      }
      reader->return_loan(samples, infos);
    }
  }
  void on_subscription_matched(eprosima::fastdds::dds::DataReader*,
                               const eprosima::fastdds::dds::SubscriptionMatchedStatus& info) override {
    matches_.Set(info.current_count);
  }
  // The status callbacks only count and log (the first time, then every 1000th): they run on
  // middleware threads.
  static bool ShouldLog(std::uint64_t n) { return n == 1 || n % 1000 == 0; }
  void on_sample_lost(eprosima::fastdds::dds::DataReader*,
                      const eprosima::fastdds::dds::SampleLostStatus& status) override {
    samples_lost_ = static_cast<std::uint64_t>(status.total_count);
    if (ShouldLog(samples_lost_)) {
      std::fprintf(stderr, "swarmtwin: %s: %llu samples lost by the middleware so far\n",
                   detail::TopicLabel(TopicTraits<T>::kTopic).c_str(),
                   static_cast<unsigned long long>(samples_lost_.load()));
    }
  }
  void on_sample_rejected(eprosima::fastdds::dds::DataReader*,
                          const eprosima::fastdds::dds::SampleRejectedStatus& status) override {
    samples_rejected_ = static_cast<std::uint64_t>(status.total_count);
    if (ShouldLog(samples_rejected_)) {
      std::fprintf(stderr,
                   "swarmtwin: %s: %llu samples refused by the middleware so far (last reason %d: "
                   "1 instance limit, 2 sample limit, 3 per-instance limit; see idl/README.md)\n",
                   detail::TopicLabel(TopicTraits<T>::kTopic).c_str(),
                   static_cast<unsigned long long>(samples_rejected_.load()),
                   static_cast<int>(status.last_reason));
    }
  }
  void on_requested_incompatible_qos(
      eprosima::fastdds::dds::DataReader*,
      const eprosima::fastdds::dds::RequestedIncompatibleQosStatus& status) override {
    incompatible_writers_ = static_cast<std::uint64_t>(status.total_count);
    if (ShouldLog(incompatible_writers_)) {
      std::fprintf(stderr,
                   "swarmtwin: %s: a writer can never match this reader: incompatible QoS policy "
                   "id %u (e.g. 23 data representation: offer XCDR1; 2 durability, 11 "
                   "reliability; see idl/README.md)\n",
                   detail::TopicLabel(TopicTraits<T>::kTopic).c_str(),
                   static_cast<unsigned>(status.last_policy_id));
    }
  }

  Participant& participant_;
  eprosima::fastdds::dds::TypeSupport type_;
  Callback callback_;
  DataSignal* signal_{nullptr};
  eprosima::fastdds::dds::ContentFilteredTopic* filtered_topic_{nullptr};  // deleted after reader_
  eprosima::fastdds::dds::DataReader* reader_{nullptr};
  detail::MatchWaiter matches_;
  std::mutex data_mutex_;
  std::condition_variable data_cv_;
  std::uint64_t notifications_{0};  // guarded by data_mutex_
  std::atomic<std::uint64_t> callback_failures_{0};
  std::atomic<std::uint64_t> samples_lost_{0};
  std::atomic<std::uint64_t> samples_rejected_{0};
  std::atomic<std::uint64_t> incompatible_writers_{0};
};

}  // namespace swarmtwin::dds
