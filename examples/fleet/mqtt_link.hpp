// A robot's MQTT connection over libmosquitto: a persistent session (fixed client id, clean_session = false),
// QoS 1 subscriptions, and a queue between libmosquitto's network thread and the robot's single journal writer.
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <mosquitto.h>

namespace feeler::fleet {

class MqttLink {
 public:
  struct Settings {
    std::string host = "127.0.0.1";
    int port = 1883;
    std::string client_id;     ///< fixed per robot: the broker keeps its session (and queue) under it
    std::string subscription;  ///< a topic filter, subscribed with QoS 1 on every connect
    int keepalive_s = 10;
  };
  struct Inbound {
    std::string topic;
    std::vector<unsigned char> payload;
    bool retained = false;  ///< sent from the broker's retained store on subscribing, not live
  };
  /// What happened on the network thread since the last take().
  struct Events {
    std::vector<Inbound> messages;
    std::vector<int> acknowledged;   ///< mids the broker acknowledged (PUBACK)
    int connects = 0;                ///< CONNACKs accepted (each is followed by a subscription)
    std::vector<std::string> notes;  ///< connection failures and losses, for the log
    bool empty() const { return messages.empty() && acknowledged.empty() && connects == 0 && notes.empty(); }
  };

  /// `on_puback` runs on the network thread when a PUBACK arrives, before the robot hears of it (crash tests).
  explicit MqttLink(Settings s, std::function<void()> on_puback = {}) : s_(std::move(s)), on_puback_(on_puback) {
    if (s_.client_id.empty() || s_.subscription.empty())
      throw std::invalid_argument("MqttLink: client id and subscription are required");
    static const int init = mosquitto_lib_init();
    if (init != MOSQ_ERR_SUCCESS) throw std::runtime_error("mosquitto_lib_init failed");
    m_ = mosquitto_new(s_.client_id.c_str(), /*clean_session=*/false, this);
    if (!m_) throw std::runtime_error("mosquitto_new failed");
    mosquitto_connect_callback_set(m_, &MqttLink::connected);
    mosquitto_disconnect_callback_set(m_, &MqttLink::disconnected);
    mosquitto_message_callback_set(m_, &MqttLink::received);
    mosquitto_publish_callback_set(m_, &MqttLink::acked);
    mosquitto_max_inflight_messages_set(m_, 0);  // no client-side limit: the broker's max_inflight governs
    mosquitto_reconnect_delay_set(m_, 1, 5, true);
  }
  MqttLink(const MqttLink&) = delete;
  MqttLink& operator=(const MqttLink&) = delete;
  ~MqttLink() {
    stop();
    mosquitto_destroy(m_);
  }

  /// Starts the network thread and connects (and reconnects) in the background.
  void start() {
    check(mosquitto_loop_start(m_), "mosquitto_loop_start");
    const int rc = mosquitto_connect_async(m_, s_.host.c_str(), s_.port, s_.keepalive_s);
    if (rc != MOSQ_ERR_SUCCESS) note(std::string("connect: ") + mosquitto_strerror(rc) + " (retrying)");
    started_ = true;
  }
  void stop() {
    if (!started_) return;
    started_ = false;
    mosquitto_disconnect(m_);
    mosquitto_loop_stop(m_, false);
  }

  /// Publishes with QoS 1; the message id, or nullopt when it was not handed to the connection (not connected).
  std::optional<int> publish(const std::string& topic, const std::vector<unsigned char>& payload, bool retain) {
    int mid = 0;
    const int rc =
        mosquitto_publish(m_, &mid, topic.c_str(), static_cast<int>(payload.size()), payload.data(), 1, retain);
    if (rc != MOSQ_ERR_SUCCESS) return std::nullopt;
    return mid;
  }

  /// Waits up to `timeout` for something to happen, then takes what has.
  Events take(std::chrono::milliseconds timeout) {
    std::unique_lock lock(mutex_);
    if (pending_.empty()) wake_.wait_for(lock, timeout, [&] { return !pending_.empty(); });
    Events out = std::move(pending_);
    pending_ = {};
    return out;
  }

 private:
  static MqttLink& self(void* obj) { return *static_cast<MqttLink*>(obj); }
  static void check(int rc, const char* what) {
    if (rc != MOSQ_ERR_SUCCESS) throw std::runtime_error(std::string(what) + ": " + mosquitto_strerror(rc));
  }
  template <class F>
  void push(F&& f) {
    {
      std::lock_guard lock(mutex_);
      f(pending_);
    }
    wake_.notify_one();
  }
  void note(std::string text) {
    push([&](Events& e) { e.notes.push_back(std::move(text)); });
  }

  static void connected(mosquitto* m, void* obj, int rc) {
    MqttLink& l = self(obj);
    if (rc != 0) return l.note(std::string("connection refused: ") + mosquitto_connack_string(rc));
    const int s = mosquitto_subscribe(m, nullptr, l.s_.subscription.c_str(), 1);
    if (s != MOSQ_ERR_SUCCESS) l.note(std::string("subscribe: ") + mosquitto_strerror(s));
    l.push([](Events& e) { ++e.connects; });
  }
  static void disconnected(mosquitto*, void* obj, int rc) {
    if (rc != 0) self(obj).note(std::string("connection lost: ") + mosquitto_strerror(rc) + " (reconnecting)");
  }
  static void received(mosquitto*, void* obj, const mosquitto_message* msg) {
    const auto* p = static_cast<const unsigned char*>(msg->payload);
    Inbound in{msg->topic, std::vector<unsigned char>(p, p + msg->payloadlen), msg->retain};
    self(obj).push([&](Events& e) { e.messages.push_back(std::move(in)); });
  }
  static void acked(mosquitto*, void* obj, int mid) {
    MqttLink& l = self(obj);
    if (l.on_puback_) l.on_puback_();
    l.push([&](Events& e) { e.acknowledged.push_back(mid); });
  }

  Settings s_;
  std::function<void()> on_puback_;
  mosquitto* m_ = nullptr;
  bool started_ = false;
  std::mutex mutex_;
  std::condition_variable wake_;
  Events pending_;
};

}  // namespace feeler::fleet
