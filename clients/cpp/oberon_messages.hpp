// Generated from the OberonSuite message catalogue by `oberon msg gen cpp clients/cpp`
// (serde-generate, protocol 2); do not edit: a test fails when it is stale.
#pragma once

#include "serde.hpp"
#include "bincode.hpp"

namespace oberon_messages {

    struct LinkIncident {
        uint64_t at;
        std::string process;
        std::string address;
        std::string reason;

        friend bool operator==(const LinkIncident&, const LinkIncident&);
        std::vector<uint8_t> bincodeSerialize() const;
        static LinkIncident bincodeDeserialize(std::vector<uint8_t>);
    };

    struct SubscriptionInfo {
        uint32_t id;
        std::string name;
        std::string source;

        friend bool operator==(const SubscriptionInfo&, const SubscriptionInfo&);
        std::vector<uint8_t> bincodeSerialize() const;
        static SubscriptionInfo bincodeDeserialize(std::vector<uint8_t>);
    };

    struct ProcessStatus {
        std::string name;
        std::string address;
        std::string version;
        uint64_t since;
        bool replay;
        double msgs_in_per_s;
        double msgs_out_per_s;
        double bytes_in_per_s;
        double bytes_out_per_s;
        double msgs_in_per_s_10s;
        double msgs_out_per_s_10s;
        double bytes_in_per_s_10s;
        double bytes_out_per_s_10s;
        uint64_t msgs_in;
        uint64_t msgs_out;
        uint64_t drops;
        uint64_t queued_frames;
        std::vector<oberon_messages::SubscriptionInfo> subscriptions;

        friend bool operator==(const ProcessStatus&, const ProcessStatus&);
        std::vector<uint8_t> bincodeSerialize() const;
        static ProcessStatus bincodeDeserialize(std::vector<uint8_t>);
    };

    struct HubStatus {
        std::string hub_version;
        std::string listen;
        uint64_t started;
        uint64_t now;
        std::vector<oberon_messages::ProcessStatus> processes;
        uint64_t frames_routed;
        std::vector<oberon_messages::LinkIncident> recent_incidents;

        friend bool operator==(const HubStatus&, const HubStatus&);
        std::vector<uint8_t> bincodeSerialize() const;
        static HubStatus bincodeDeserialize(std::vector<uint8_t>);
    };

    struct AbsoluteLandmark {
        uint32_t id;
        double x;
        double y;
        std::array<double, 4> cov;

        friend bool operator==(const AbsoluteLandmark&, const AbsoluteLandmark&);
        std::vector<uint8_t> bincodeSerialize() const;
        static AbsoluteLandmark bincodeDeserialize(std::vector<uint8_t>);
    };

    struct MapFilter {

        struct gpf {
            friend bool operator==(const gpf&, const gpf&);
            std::vector<uint8_t> bincodeSerialize() const;
            static gpf bincodeDeserialize(std::vector<uint8_t>);
        };

        struct amf {
            friend bool operator==(const amf&, const amf&);
            std::vector<uint8_t> bincodeSerialize() const;
            static amf bincodeDeserialize(std::vector<uint8_t>);
        };

        std::variant<gpf, amf> value;

        friend bool operator==(const MapFilter&, const MapFilter&);
        std::vector<uint8_t> bincodeSerialize() const;
        static MapFilter bincodeDeserialize(std::vector<uint8_t>);
    };

    struct MapAbsolute {
        oberon_messages::MapFilter filter;
        std::vector<oberon_messages::AbsoluteLandmark> landmarks;

        friend bool operator==(const MapAbsolute&, const MapAbsolute&);
        std::vector<uint8_t> bincodeSerialize() const;
        static MapAbsolute bincodeDeserialize(std::vector<uint8_t>);
    };

    struct PidMode {

        struct manual {
            friend bool operator==(const manual&, const manual&);
            std::vector<uint8_t> bincodeSerialize() const;
            static manual bincodeDeserialize(std::vector<uint8_t>);
        };

        struct helm {
            friend bool operator==(const helm&, const helm&);
            std::vector<uint8_t> bincodeSerialize() const;
            static helm bincodeDeserialize(std::vector<uint8_t>);
        };

        struct off {
            friend bool operator==(const off&, const off&);
            std::vector<uint8_t> bincodeSerialize() const;
            static off bincodeDeserialize(std::vector<uint8_t>);
        };

        std::variant<manual, helm, off> value;

        friend bool operator==(const PidMode&, const PidMode&);
        std::vector<uint8_t> bincodeSerialize() const;
        static PidMode bincodeDeserialize(std::vector<uint8_t>);
    };

    struct ThrusterCmd {
        double port;
        double starboard;
        double vertical;

        friend bool operator==(const ThrusterCmd&, const ThrusterCmd&);
        std::vector<uint8_t> bincodeSerialize() const;
        static ThrusterCmd bincodeDeserialize(std::vector<uint8_t>);
    };

    struct PidStatus {
        oberon_messages::PidMode mode;
        double heading_setpoint;
        double depth_setpoint;
        double surge_setpoint;
        double heading_error;
        double depth_error;
        oberon_messages::ThrusterCmd output;
        std::optional<uint32_t> waypoint;
        std::optional<std::string> stopped;

        friend bool operator==(const PidStatus&, const PidStatus&);
        std::vector<uint8_t> bincodeSerialize() const;
        static PidStatus bincodeDeserialize(std::vector<uint8_t>);
    };

    struct AlarmLevel {

        struct warning {
            friend bool operator==(const warning&, const warning&);
            std::vector<uint8_t> bincodeSerialize() const;
            static warning bincodeDeserialize(std::vector<uint8_t>);
        };

        struct critical {
            friend bool operator==(const critical&, const critical&);
            std::vector<uint8_t> bincodeSerialize() const;
            static critical bincodeDeserialize(std::vector<uint8_t>);
        };

        std::variant<warning, critical> value;

        friend bool operator==(const AlarmLevel&, const AlarmLevel&);
        std::vector<uint8_t> bincodeSerialize() const;
        static AlarmLevel bincodeDeserialize(std::vector<uint8_t>);
    };

    struct Alarm {
        oberon_messages::AlarmLevel level;
        std::string what;
        double value;

        friend bool operator==(const Alarm&, const Alarm&);
        std::vector<uint8_t> bincodeSerialize() const;
        static Alarm bincodeDeserialize(std::vector<uint8_t>);
    };

    struct Overflow {

        struct DropOldest {
            friend bool operator==(const DropOldest&, const DropOldest&);
            std::vector<uint8_t> bincodeSerialize() const;
            static DropOldest bincodeDeserialize(std::vector<uint8_t>);
        };

        struct DropNewest {
            friend bool operator==(const DropNewest&, const DropNewest&);
            std::vector<uint8_t> bincodeSerialize() const;
            static DropNewest bincodeDeserialize(std::vector<uint8_t>);
        };

        std::variant<DropOldest, DropNewest> value;

        friend bool operator==(const Overflow&, const Overflow&);
        std::vector<uint8_t> bincodeSerialize() const;
        static Overflow bincodeDeserialize(std::vector<uint8_t>);
    };

    struct Hello {
        std::string name;
        std::string version;
        std::optional<std::string> token;
        bool replay;
        uint32_t queue_frames;
        uint64_t queue_bytes;
        oberon_messages::Overflow overflow;

        friend bool operator==(const Hello&, const Hello&);
        std::vector<uint8_t> bincodeSerialize() const;
        static Hello bincodeDeserialize(std::vector<uint8_t>);
    };

    struct RefuseReason {

        struct NameInUse {
            friend bool operator==(const NameInUse&, const NameInUse&);
            std::vector<uint8_t> bincodeSerialize() const;
            static NameInUse bincodeDeserialize(std::vector<uint8_t>);
        };

        struct BadName {
            friend bool operator==(const BadName&, const BadName&);
            std::vector<uint8_t> bincodeSerialize() const;
            static BadName bincodeDeserialize(std::vector<uint8_t>);
        };

        struct ProtocolMismatch {
            uint16_t client;
            uint16_t hub;

            friend bool operator==(const ProtocolMismatch&, const ProtocolMismatch&);
            std::vector<uint8_t> bincodeSerialize() const;
            static ProtocolMismatch bincodeDeserialize(std::vector<uint8_t>);
        };

        struct AuthFailed {
            friend bool operator==(const AuthFailed&, const AuthFailed&);
            std::vector<uint8_t> bincodeSerialize() const;
            static AuthFailed bincodeDeserialize(std::vector<uint8_t>);
        };

        struct BadHello {
            friend bool operator==(const BadHello&, const BadHello&);
            std::vector<uint8_t> bincodeSerialize() const;
            static BadHello bincodeDeserialize(std::vector<uint8_t>);
        };

        std::variant<NameInUse, BadName, ProtocolMismatch, AuthFailed, BadHello> value;

        friend bool operator==(const RefuseReason&, const RefuseReason&);
        std::vector<uint8_t> bincodeSerialize() const;
        static RefuseReason bincodeDeserialize(std::vector<uint8_t>);
    };

    struct HelloReply {

        struct Welcome {
            std::string hub_version;
            uint32_t max_frame;
            uint32_t ping_interval_ms;

            friend bool operator==(const Welcome&, const Welcome&);
            std::vector<uint8_t> bincodeSerialize() const;
            static Welcome bincodeDeserialize(std::vector<uint8_t>);
        };

        struct Refused {
            oberon_messages::RefuseReason reason;
            std::string message;

            friend bool operator==(const Refused&, const Refused&);
            std::vector<uint8_t> bincodeSerialize() const;
            static Refused bincodeDeserialize(std::vector<uint8_t>);
        };

        std::variant<Welcome, Refused> value;

        friend bool operator==(const HelloReply&, const HelloReply&);
        std::vector<uint8_t> bincodeSerialize() const;
        static HelloReply bincodeDeserialize(std::vector<uint8_t>);
    };

    struct RelativeState {
        uint32_t i;
        uint32_t j;
        std::array<double, 2> estimate;
        std::array<double, 4> cov;

        friend bool operator==(const RelativeState&, const RelativeState&);
        std::vector<uint8_t> bincodeSerialize() const;
        static RelativeState bincodeDeserialize(std::vector<uint8_t>);
    };

    struct MapRelative {
        std::vector<oberon_messages::RelativeState> unconstrained;
        std::vector<oberon_messages::RelativeState> constrained;
        uint32_t loops_used;

        friend bool operator==(const MapRelative&, const MapRelative&);
        std::vector<uint8_t> bincodeSerialize() const;
        static MapRelative bincodeDeserialize(std::vector<uint8_t>);
    };

    struct PidAxis {

        struct heading {
            friend bool operator==(const heading&, const heading&);
            std::vector<uint8_t> bincodeSerialize() const;
            static heading bincodeDeserialize(std::vector<uint8_t>);
        };

        struct depth {
            friend bool operator==(const depth&, const depth&);
            std::vector<uint8_t> bincodeSerialize() const;
            static depth bincodeDeserialize(std::vector<uint8_t>);
        };

        std::variant<heading, depth> value;

        friend bool operator==(const PidAxis&, const PidAxis&);
        std::vector<uint8_t> bincodeSerialize() const;
        static PidAxis bincodeDeserialize(std::vector<uint8_t>);
    };

    struct PidGains {
        oberon_messages::PidAxis axis;
        double kp;
        double ki;
        double kd;

        friend bool operator==(const PidGains&, const PidGains&);
        std::vector<uint8_t> bincodeSerialize() const;
        static PidGains bincodeDeserialize(std::vector<uint8_t>);
    };

    struct PidSetpoint {
        std::optional<double> heading;
        std::optional<double> depth;
        std::optional<double> surge;
        std::optional<oberon_messages::PidMode> mode;

        friend bool operator==(const PidSetpoint&, const PidSetpoint&);
        std::vector<uint8_t> bincodeSerialize() const;
        static PidSetpoint bincodeDeserialize(std::vector<uint8_t>);
    };

    struct PlaybackCommand {

        struct pause {
            friend bool operator==(const pause&, const pause&);
            std::vector<uint8_t> bincodeSerialize() const;
            static pause bincodeDeserialize(std::vector<uint8_t>);
        };

        struct resume {
            friend bool operator==(const resume&, const resume&);
            std::vector<uint8_t> bincodeSerialize() const;
            static resume bincodeDeserialize(std::vector<uint8_t>);
        };

        struct seek {
            friend bool operator==(const seek&, const seek&);
            std::vector<uint8_t> bincodeSerialize() const;
            static seek bincodeDeserialize(std::vector<uint8_t>);
        };

        struct seek_by {
            friend bool operator==(const seek_by&, const seek_by&);
            std::vector<uint8_t> bincodeSerialize() const;
            static seek_by bincodeDeserialize(std::vector<uint8_t>);
        };

        struct rate {
            friend bool operator==(const rate&, const rate&);
            std::vector<uint8_t> bincodeSerialize() const;
            static rate bincodeDeserialize(std::vector<uint8_t>);
        };

        struct step {
            friend bool operator==(const step&, const step&);
            std::vector<uint8_t> bincodeSerialize() const;
            static step bincodeDeserialize(std::vector<uint8_t>);
        };

        std::variant<pause, resume, seek, seek_by, rate, step> value;

        friend bool operator==(const PlaybackCommand&, const PlaybackCommand&);
        std::vector<uint8_t> bincodeSerialize() const;
        static PlaybackCommand bincodeDeserialize(std::vector<uint8_t>);
    };

    struct PlaybackControl {
        std::string target;
        oberon_messages::PlaybackCommand command;
        double value;

        friend bool operator==(const PlaybackControl&, const PlaybackControl&);
        std::vector<uint8_t> bincodeSerialize() const;
        static PlaybackControl bincodeDeserialize(std::vector<uint8_t>);
    };

    struct WorldLandmark {
        uint32_t id;
        double x;
        double y;

        friend bool operator==(const WorldLandmark&, const WorldLandmark&);
        std::vector<uint8_t> bincodeSerialize() const;
        static WorldLandmark bincodeDeserialize(std::vector<uint8_t>);
    };

    struct SimWorld {
        double pool_length;
        double pool_width;
        std::vector<oberon_messages::WorldLandmark> landmarks;

        friend bool operator==(const SimWorld&, const SimWorld&);
        std::vector<uint8_t> bincodeSerialize() const;
        static SimWorld bincodeDeserialize(std::vector<uint8_t>);
    };

    struct VehiclePose {
        oberon_messages::MapFilter filter;
        double x;
        double y;
        std::array<double, 4> cov;

        friend bool operator==(const VehiclePose&, const VehiclePose&);
        std::vector<uint8_t> bincodeSerialize() const;
        static VehiclePose bincodeDeserialize(std::vector<uint8_t>);
    };

    struct AppStatus {
        double uptime;
        double tick_rate;
        double tick_rate_wanted;
        double mail_rate;
        double handler_p50;
        double handler_max;
        uint32_t inbox_depth;
        uint64_t mail;
        uint64_t bad_mail;
        uint64_t dropped;
        std::vector<std::string> warnings;

        friend bool operator==(const AppStatus&, const AppStatus&);
        std::vector<uint8_t> bincodeSerialize() const;
        static AppStatus bincodeDeserialize(std::vector<uint8_t>);
    };

    struct Control {

        struct Subscribe {
            uint32_t id;
            std::string name;
            std::string source;

            friend bool operator==(const Subscribe&, const Subscribe&);
            std::vector<uint8_t> bincodeSerialize() const;
            static Subscribe bincodeDeserialize(std::vector<uint8_t>);
        };

        struct Unsubscribe {
            uint32_t id;

            friend bool operator==(const Unsubscribe&, const Unsubscribe&);
            std::vector<uint8_t> bincodeSerialize() const;
            static Unsubscribe bincodeDeserialize(std::vector<uint8_t>);
        };

        struct StatusRequest {
            friend bool operator==(const StatusRequest&, const StatusRequest&);
            std::vector<uint8_t> bincodeSerialize() const;
            static StatusRequest bincodeDeserialize(std::vector<uint8_t>);
        };

        struct Ping {
            uint64_t nonce;

            friend bool operator==(const Ping&, const Ping&);
            std::vector<uint8_t> bincodeSerialize() const;
            static Ping bincodeDeserialize(std::vector<uint8_t>);
        };

        struct Pong {
            uint64_t nonce;

            friend bool operator==(const Pong&, const Pong&);
            std::vector<uint8_t> bincodeSerialize() const;
            static Pong bincodeDeserialize(std::vector<uint8_t>);
        };

        struct DeliveryError {
            uint64_t seq;
            std::string dest;
            std::string reason;

            friend bool operator==(const DeliveryError&, const DeliveryError&);
            std::vector<uint8_t> bincodeSerialize() const;
            static DeliveryError bincodeDeserialize(std::vector<uint8_t>);
        };

        struct Dropped {
            uint64_t count;

            friend bool operator==(const Dropped&, const Dropped&);
            std::vector<uint8_t> bincodeSerialize() const;
            static Dropped bincodeDeserialize(std::vector<uint8_t>);
        };

        struct PingTimeout {
            uint32_t ms;

            friend bool operator==(const PingTimeout&, const PingTimeout&);
            std::vector<uint8_t> bincodeSerialize() const;
            static PingTimeout bincodeDeserialize(std::vector<uint8_t>);
        };

        struct Discarded {
            uint64_t count;
            uint64_t at;

            friend bool operator==(const Discarded&, const Discarded&);
            std::vector<uint8_t> bincodeSerialize() const;
            static Discarded bincodeDeserialize(std::vector<uint8_t>);
        };

        std::variant<Subscribe, Unsubscribe, StatusRequest, Ping, Pong, DeliveryError, Dropped, PingTimeout, Discarded> value;

        friend bool operator==(const Control&, const Control&);
        std::vector<uint8_t> bincodeSerialize() const;
        static Control bincodeDeserialize(std::vector<uint8_t>);
    };

    struct Depth {
        double depth;
        double sigma;

        friend bool operator==(const Depth&, const Depth&);
        std::vector<uint8_t> bincodeSerialize() const;
        static Depth bincodeDeserialize(std::vector<uint8_t>);
    };

    struct Header {
        std::string name;
        std::string source;
        std::optional<std::string> dest;
        uint64_t seq;
        uint64_t stamp;
        uint32_t schema;

        friend bool operator==(const Header&, const Header&);
        std::vector<uint8_t> bincodeSerialize() const;
        static Header bincodeDeserialize(std::vector<uint8_t>);
    };

    struct Heading {
        double heading;
        double sigma;

        friend bool operator==(const Heading&, const Heading&);
        std::vector<uint8_t> bincodeSerialize() const;
        static Heading bincodeDeserialize(std::vector<uint8_t>);
    };

    struct HubProcessJoined {
        std::string name;
        std::string address;
        std::string version;
        uint64_t since;
        bool replay;

        friend bool operator==(const HubProcessJoined&, const HubProcessJoined&);
        std::vector<uint8_t> bincodeSerialize() const;
        static HubProcessJoined bincodeDeserialize(std::vector<uint8_t>);
    };

    struct HubProcessLeft {
        std::string name;
        std::string address;
        std::string reason;

        friend bool operator==(const HubProcessLeft&, const HubProcessLeft&);
        std::vector<uint8_t> bincodeSerialize() const;
        static HubProcessLeft bincodeDeserialize(std::vector<uint8_t>);
    };

    struct KeyValues {
        std::map<std::string, std::string> fields;

        friend bool operator==(const KeyValues&, const KeyValues&);
        std::vector<uint8_t> bincodeSerialize() const;
        static KeyValues bincodeDeserialize(std::vector<uint8_t>);
    };

    struct LandmarkObs {
        double range;
        double bearing;
        double sigma_range;
        double sigma_bearing;
        double heading;
        double sigma_heading;
        std::optional<uint32_t> label;
        uint64_t stamp;

        friend bool operator==(const LandmarkObs&, const LandmarkObs&);
        std::vector<uint8_t> bincodeSerialize() const;
        static LandmarkObs bincodeDeserialize(std::vector<uint8_t>);
    };

    struct LandmarkObsV1 {
        double range;
        double bearing;
        double sigma_range;
        double sigma_bearing;
        double heading;
        double sigma_heading;
        std::optional<uint32_t> label;

        friend bool operator==(const LandmarkObsV1&, const LandmarkObsV1&);
        std::vector<uint8_t> bincodeSerialize() const;
        static LandmarkObsV1 bincodeDeserialize(std::vector<uint8_t>);
    };

    struct LoggerStatus {
        std::string file;
        uint64_t messages;
        uint64_t bytes;
        uint64_t drops;
        std::string error;
        uint64_t gaps;
        uint64_t lost;

        friend bool operator==(const LoggerStatus&, const LoggerStatus&);
        std::vector<uint8_t> bincodeSerialize() const;
        static LoggerStatus bincodeDeserialize(std::vector<uint8_t>);
    };

    struct LoggerStatusV1 {
        std::string file;
        uint64_t messages;
        uint64_t bytes;
        uint64_t drops;
        std::string error;

        friend bool operator==(const LoggerStatusV1&, const LoggerStatusV1&);
        std::vector<uint8_t> bincodeSerialize() const;
        static LoggerStatusV1 bincodeDeserialize(std::vector<uint8_t>);
    };

    struct Odometry {
        double v;
        double w;
        uint64_t stamp;

        friend bool operator==(const Odometry&, const Odometry&);
        std::vector<uint8_t> bincodeSerialize() const;
        static Odometry bincodeDeserialize(std::vector<uint8_t>);
    };

    struct PlaybackClock {
        uint64_t log_time;
        double rate;
        bool paused;

        friend bool operator==(const PlaybackClock&, const PlaybackClock&);
        std::vector<uint8_t> bincodeSerialize() const;
        static PlaybackClock bincodeDeserialize(std::vector<uint8_t>);
    };

    struct PlaybackStatus {
        std::string file;
        double position_s;
        double duration_s;
        double rate;
        bool paused;
        uint64_t sent;

        friend bool operator==(const PlaybackStatus&, const PlaybackStatus&);
        std::vector<uint8_t> bincodeSerialize() const;
        static PlaybackStatus bincodeDeserialize(std::vector<uint8_t>);
    };

    struct PrincipalReturn {
        double bearing;
        double range;

        friend bool operator==(const PrincipalReturn&, const PrincipalReturn&);
        std::vector<uint8_t> bincodeSerialize() const;
        static PrincipalReturn bincodeDeserialize(std::vector<uint8_t>);
    };

    struct SimTruth {
        double x;
        double y;
        double depth;
        double psi;
        double surge;
        double yaw_rate;

        friend bool operator==(const SimTruth&, const SimTruth&);
        std::vector<uint8_t> bincodeSerialize() const;
        static SimTruth bincodeDeserialize(std::vector<uint8_t>);
    };

    struct SonarPing {
        double bearing;
        double max_range;
        std::vector<uint8_t> bins;

        friend bool operator==(const SonarPing&, const SonarPing&);
        std::vector<uint8_t> bincodeSerialize() const;
        static SonarPing bincodeDeserialize(std::vector<uint8_t>);
    };

    struct VsiQuery {
        std::string variable;

        friend bool operator==(const VsiQuery&, const VsiQuery&);
        std::vector<uint8_t> bincodeSerialize() const;
        static VsiQuery bincodeDeserialize(std::vector<uint8_t>);
    };

    struct VsiReply {
        std::string variable;
        bool found;
        double value;
        double sigma;
        uint64_t stamp;
        double age;
        std::string source;
        uint32_t schema;
        std::vector<uint8_t> payload;

        friend bool operator==(const VsiReply&, const VsiReply&);
        std::vector<uint8_t> bincodeSerialize() const;
        static VsiReply bincodeDeserialize(std::vector<uint8_t>);
    };

    struct YawRate {
        double rate;

        friend bool operator==(const YawRate&, const YawRate&);
        std::vector<uint8_t> bincodeSerialize() const;
        static YawRate bincodeDeserialize(std::vector<uint8_t>);
    };

} // end of namespace oberon_messages


namespace oberon_messages {

    inline bool operator==(const AbsoluteLandmark &lhs, const AbsoluteLandmark &rhs) {
        if (!(lhs.id == rhs.id)) { return false; }
        if (!(lhs.x == rhs.x)) { return false; }
        if (!(lhs.y == rhs.y)) { return false; }
        if (!(lhs.cov == rhs.cov)) { return false; }
        return true;
    }

    inline std::vector<uint8_t> AbsoluteLandmark::bincodeSerialize() const {
        auto serializer = serde::BincodeSerializer();
        serde::Serializable<AbsoluteLandmark>::serialize(*this, serializer);
        return std::move(serializer).bytes();
    }

    inline AbsoluteLandmark AbsoluteLandmark::bincodeDeserialize(std::vector<uint8_t> input) {
        auto deserializer = serde::BincodeDeserializer(input);
        auto value = serde::Deserializable<AbsoluteLandmark>::deserialize(deserializer);
        if (deserializer.get_buffer_offset() < input.size()) {
            throw serde::deserialization_error("Some input bytes were not read");
        }
        return value;
    }

} // end of namespace oberon_messages

template <>
template <typename Serializer>
void serde::Serializable<oberon_messages::AbsoluteLandmark>::serialize(const oberon_messages::AbsoluteLandmark &obj, Serializer &serializer) {
    serializer.increase_container_depth();
    serde::Serializable<decltype(obj.id)>::serialize(obj.id, serializer);
    serde::Serializable<decltype(obj.x)>::serialize(obj.x, serializer);
    serde::Serializable<decltype(obj.y)>::serialize(obj.y, serializer);
    serde::Serializable<decltype(obj.cov)>::serialize(obj.cov, serializer);
    serializer.decrease_container_depth();
}

template <>
template <typename Deserializer>
oberon_messages::AbsoluteLandmark serde::Deserializable<oberon_messages::AbsoluteLandmark>::deserialize(Deserializer &deserializer) {
    deserializer.increase_container_depth();
    oberon_messages::AbsoluteLandmark obj;
    obj.id = serde::Deserializable<decltype(obj.id)>::deserialize(deserializer);
    obj.x = serde::Deserializable<decltype(obj.x)>::deserialize(deserializer);
    obj.y = serde::Deserializable<decltype(obj.y)>::deserialize(deserializer);
    obj.cov = serde::Deserializable<decltype(obj.cov)>::deserialize(deserializer);
    deserializer.decrease_container_depth();
    return obj;
}

namespace oberon_messages {

    inline bool operator==(const Alarm &lhs, const Alarm &rhs) {
        if (!(lhs.level == rhs.level)) { return false; }
        if (!(lhs.what == rhs.what)) { return false; }
        if (!(lhs.value == rhs.value)) { return false; }
        return true;
    }

    inline std::vector<uint8_t> Alarm::bincodeSerialize() const {
        auto serializer = serde::BincodeSerializer();
        serde::Serializable<Alarm>::serialize(*this, serializer);
        return std::move(serializer).bytes();
    }

    inline Alarm Alarm::bincodeDeserialize(std::vector<uint8_t> input) {
        auto deserializer = serde::BincodeDeserializer(input);
        auto value = serde::Deserializable<Alarm>::deserialize(deserializer);
        if (deserializer.get_buffer_offset() < input.size()) {
            throw serde::deserialization_error("Some input bytes were not read");
        }
        return value;
    }

} // end of namespace oberon_messages

template <>
template <typename Serializer>
void serde::Serializable<oberon_messages::Alarm>::serialize(const oberon_messages::Alarm &obj, Serializer &serializer) {
    serializer.increase_container_depth();
    serde::Serializable<decltype(obj.level)>::serialize(obj.level, serializer);
    serde::Serializable<decltype(obj.what)>::serialize(obj.what, serializer);
    serde::Serializable<decltype(obj.value)>::serialize(obj.value, serializer);
    serializer.decrease_container_depth();
}

template <>
template <typename Deserializer>
oberon_messages::Alarm serde::Deserializable<oberon_messages::Alarm>::deserialize(Deserializer &deserializer) {
    deserializer.increase_container_depth();
    oberon_messages::Alarm obj;
    obj.level = serde::Deserializable<decltype(obj.level)>::deserialize(deserializer);
    obj.what = serde::Deserializable<decltype(obj.what)>::deserialize(deserializer);
    obj.value = serde::Deserializable<decltype(obj.value)>::deserialize(deserializer);
    deserializer.decrease_container_depth();
    return obj;
}

namespace oberon_messages {

    inline bool operator==(const AlarmLevel &lhs, const AlarmLevel &rhs) {
        if (!(lhs.value == rhs.value)) { return false; }
        return true;
    }

    inline std::vector<uint8_t> AlarmLevel::bincodeSerialize() const {
        auto serializer = serde::BincodeSerializer();
        serde::Serializable<AlarmLevel>::serialize(*this, serializer);
        return std::move(serializer).bytes();
    }

    inline AlarmLevel AlarmLevel::bincodeDeserialize(std::vector<uint8_t> input) {
        auto deserializer = serde::BincodeDeserializer(input);
        auto value = serde::Deserializable<AlarmLevel>::deserialize(deserializer);
        if (deserializer.get_buffer_offset() < input.size()) {
            throw serde::deserialization_error("Some input bytes were not read");
        }
        return value;
    }

} // end of namespace oberon_messages

template <>
template <typename Serializer>
void serde::Serializable<oberon_messages::AlarmLevel>::serialize(const oberon_messages::AlarmLevel &obj, Serializer &serializer) {
    serializer.increase_container_depth();
    serde::Serializable<decltype(obj.value)>::serialize(obj.value, serializer);
    serializer.decrease_container_depth();
}

template <>
template <typename Deserializer>
oberon_messages::AlarmLevel serde::Deserializable<oberon_messages::AlarmLevel>::deserialize(Deserializer &deserializer) {
    deserializer.increase_container_depth();
    oberon_messages::AlarmLevel obj;
    obj.value = serde::Deserializable<decltype(obj.value)>::deserialize(deserializer);
    deserializer.decrease_container_depth();
    return obj;
}

namespace oberon_messages {

    inline bool operator==(const AlarmLevel::warning &lhs, const AlarmLevel::warning &rhs) {
        return true;
    }

    inline std::vector<uint8_t> AlarmLevel::warning::bincodeSerialize() const {
        auto serializer = serde::BincodeSerializer();
        serde::Serializable<AlarmLevel::warning>::serialize(*this, serializer);
        return std::move(serializer).bytes();
    }

    inline AlarmLevel::warning AlarmLevel::warning::bincodeDeserialize(std::vector<uint8_t> input) {
        auto deserializer = serde::BincodeDeserializer(input);
        auto value = serde::Deserializable<AlarmLevel::warning>::deserialize(deserializer);
        if (deserializer.get_buffer_offset() < input.size()) {
            throw serde::deserialization_error("Some input bytes were not read");
        }
        return value;
    }

} // end of namespace oberon_messages

template <>
template <typename Serializer>
void serde::Serializable<oberon_messages::AlarmLevel::warning>::serialize(const oberon_messages::AlarmLevel::warning &obj, Serializer &serializer) {
}

template <>
template <typename Deserializer>
oberon_messages::AlarmLevel::warning serde::Deserializable<oberon_messages::AlarmLevel::warning>::deserialize(Deserializer &deserializer) {
    oberon_messages::AlarmLevel::warning obj;
    return obj;
}

namespace oberon_messages {

    inline bool operator==(const AlarmLevel::critical &lhs, const AlarmLevel::critical &rhs) {
        return true;
    }

    inline std::vector<uint8_t> AlarmLevel::critical::bincodeSerialize() const {
        auto serializer = serde::BincodeSerializer();
        serde::Serializable<AlarmLevel::critical>::serialize(*this, serializer);
        return std::move(serializer).bytes();
    }

    inline AlarmLevel::critical AlarmLevel::critical::bincodeDeserialize(std::vector<uint8_t> input) {
        auto deserializer = serde::BincodeDeserializer(input);
        auto value = serde::Deserializable<AlarmLevel::critical>::deserialize(deserializer);
        if (deserializer.get_buffer_offset() < input.size()) {
            throw serde::deserialization_error("Some input bytes were not read");
        }
        return value;
    }

} // end of namespace oberon_messages

template <>
template <typename Serializer>
void serde::Serializable<oberon_messages::AlarmLevel::critical>::serialize(const oberon_messages::AlarmLevel::critical &obj, Serializer &serializer) {
}

template <>
template <typename Deserializer>
oberon_messages::AlarmLevel::critical serde::Deserializable<oberon_messages::AlarmLevel::critical>::deserialize(Deserializer &deserializer) {
    oberon_messages::AlarmLevel::critical obj;
    return obj;
}

namespace oberon_messages {

    inline bool operator==(const AppStatus &lhs, const AppStatus &rhs) {
        if (!(lhs.uptime == rhs.uptime)) { return false; }
        if (!(lhs.tick_rate == rhs.tick_rate)) { return false; }
        if (!(lhs.tick_rate_wanted == rhs.tick_rate_wanted)) { return false; }
        if (!(lhs.mail_rate == rhs.mail_rate)) { return false; }
        if (!(lhs.handler_p50 == rhs.handler_p50)) { return false; }
        if (!(lhs.handler_max == rhs.handler_max)) { return false; }
        if (!(lhs.inbox_depth == rhs.inbox_depth)) { return false; }
        if (!(lhs.mail == rhs.mail)) { return false; }
        if (!(lhs.bad_mail == rhs.bad_mail)) { return false; }
        if (!(lhs.dropped == rhs.dropped)) { return false; }
        if (!(lhs.warnings == rhs.warnings)) { return false; }
        return true;
    }

    inline std::vector<uint8_t> AppStatus::bincodeSerialize() const {
        auto serializer = serde::BincodeSerializer();
        serde::Serializable<AppStatus>::serialize(*this, serializer);
        return std::move(serializer).bytes();
    }

    inline AppStatus AppStatus::bincodeDeserialize(std::vector<uint8_t> input) {
        auto deserializer = serde::BincodeDeserializer(input);
        auto value = serde::Deserializable<AppStatus>::deserialize(deserializer);
        if (deserializer.get_buffer_offset() < input.size()) {
            throw serde::deserialization_error("Some input bytes were not read");
        }
        return value;
    }

} // end of namespace oberon_messages

template <>
template <typename Serializer>
void serde::Serializable<oberon_messages::AppStatus>::serialize(const oberon_messages::AppStatus &obj, Serializer &serializer) {
    serializer.increase_container_depth();
    serde::Serializable<decltype(obj.uptime)>::serialize(obj.uptime, serializer);
    serde::Serializable<decltype(obj.tick_rate)>::serialize(obj.tick_rate, serializer);
    serde::Serializable<decltype(obj.tick_rate_wanted)>::serialize(obj.tick_rate_wanted, serializer);
    serde::Serializable<decltype(obj.mail_rate)>::serialize(obj.mail_rate, serializer);
    serde::Serializable<decltype(obj.handler_p50)>::serialize(obj.handler_p50, serializer);
    serde::Serializable<decltype(obj.handler_max)>::serialize(obj.handler_max, serializer);
    serde::Serializable<decltype(obj.inbox_depth)>::serialize(obj.inbox_depth, serializer);
    serde::Serializable<decltype(obj.mail)>::serialize(obj.mail, serializer);
    serde::Serializable<decltype(obj.bad_mail)>::serialize(obj.bad_mail, serializer);
    serde::Serializable<decltype(obj.dropped)>::serialize(obj.dropped, serializer);
    serde::Serializable<decltype(obj.warnings)>::serialize(obj.warnings, serializer);
    serializer.decrease_container_depth();
}

template <>
template <typename Deserializer>
oberon_messages::AppStatus serde::Deserializable<oberon_messages::AppStatus>::deserialize(Deserializer &deserializer) {
    deserializer.increase_container_depth();
    oberon_messages::AppStatus obj;
    obj.uptime = serde::Deserializable<decltype(obj.uptime)>::deserialize(deserializer);
    obj.tick_rate = serde::Deserializable<decltype(obj.tick_rate)>::deserialize(deserializer);
    obj.tick_rate_wanted = serde::Deserializable<decltype(obj.tick_rate_wanted)>::deserialize(deserializer);
    obj.mail_rate = serde::Deserializable<decltype(obj.mail_rate)>::deserialize(deserializer);
    obj.handler_p50 = serde::Deserializable<decltype(obj.handler_p50)>::deserialize(deserializer);
    obj.handler_max = serde::Deserializable<decltype(obj.handler_max)>::deserialize(deserializer);
    obj.inbox_depth = serde::Deserializable<decltype(obj.inbox_depth)>::deserialize(deserializer);
    obj.mail = serde::Deserializable<decltype(obj.mail)>::deserialize(deserializer);
    obj.bad_mail = serde::Deserializable<decltype(obj.bad_mail)>::deserialize(deserializer);
    obj.dropped = serde::Deserializable<decltype(obj.dropped)>::deserialize(deserializer);
    obj.warnings = serde::Deserializable<decltype(obj.warnings)>::deserialize(deserializer);
    deserializer.decrease_container_depth();
    return obj;
}

namespace oberon_messages {

    inline bool operator==(const Control &lhs, const Control &rhs) {
        if (!(lhs.value == rhs.value)) { return false; }
        return true;
    }

    inline std::vector<uint8_t> Control::bincodeSerialize() const {
        auto serializer = serde::BincodeSerializer();
        serde::Serializable<Control>::serialize(*this, serializer);
        return std::move(serializer).bytes();
    }

    inline Control Control::bincodeDeserialize(std::vector<uint8_t> input) {
        auto deserializer = serde::BincodeDeserializer(input);
        auto value = serde::Deserializable<Control>::deserialize(deserializer);
        if (deserializer.get_buffer_offset() < input.size()) {
            throw serde::deserialization_error("Some input bytes were not read");
        }
        return value;
    }

} // end of namespace oberon_messages

template <>
template <typename Serializer>
void serde::Serializable<oberon_messages::Control>::serialize(const oberon_messages::Control &obj, Serializer &serializer) {
    serializer.increase_container_depth();
    serde::Serializable<decltype(obj.value)>::serialize(obj.value, serializer);
    serializer.decrease_container_depth();
}

template <>
template <typename Deserializer>
oberon_messages::Control serde::Deserializable<oberon_messages::Control>::deserialize(Deserializer &deserializer) {
    deserializer.increase_container_depth();
    oberon_messages::Control obj;
    obj.value = serde::Deserializable<decltype(obj.value)>::deserialize(deserializer);
    deserializer.decrease_container_depth();
    return obj;
}

namespace oberon_messages {

    inline bool operator==(const Control::Subscribe &lhs, const Control::Subscribe &rhs) {
        if (!(lhs.id == rhs.id)) { return false; }
        if (!(lhs.name == rhs.name)) { return false; }
        if (!(lhs.source == rhs.source)) { return false; }
        return true;
    }

    inline std::vector<uint8_t> Control::Subscribe::bincodeSerialize() const {
        auto serializer = serde::BincodeSerializer();
        serde::Serializable<Control::Subscribe>::serialize(*this, serializer);
        return std::move(serializer).bytes();
    }

    inline Control::Subscribe Control::Subscribe::bincodeDeserialize(std::vector<uint8_t> input) {
        auto deserializer = serde::BincodeDeserializer(input);
        auto value = serde::Deserializable<Control::Subscribe>::deserialize(deserializer);
        if (deserializer.get_buffer_offset() < input.size()) {
            throw serde::deserialization_error("Some input bytes were not read");
        }
        return value;
    }

} // end of namespace oberon_messages

template <>
template <typename Serializer>
void serde::Serializable<oberon_messages::Control::Subscribe>::serialize(const oberon_messages::Control::Subscribe &obj, Serializer &serializer) {
    serde::Serializable<decltype(obj.id)>::serialize(obj.id, serializer);
    serde::Serializable<decltype(obj.name)>::serialize(obj.name, serializer);
    serde::Serializable<decltype(obj.source)>::serialize(obj.source, serializer);
}

template <>
template <typename Deserializer>
oberon_messages::Control::Subscribe serde::Deserializable<oberon_messages::Control::Subscribe>::deserialize(Deserializer &deserializer) {
    oberon_messages::Control::Subscribe obj;
    obj.id = serde::Deserializable<decltype(obj.id)>::deserialize(deserializer);
    obj.name = serde::Deserializable<decltype(obj.name)>::deserialize(deserializer);
    obj.source = serde::Deserializable<decltype(obj.source)>::deserialize(deserializer);
    return obj;
}

namespace oberon_messages {

    inline bool operator==(const Control::Unsubscribe &lhs, const Control::Unsubscribe &rhs) {
        if (!(lhs.id == rhs.id)) { return false; }
        return true;
    }

    inline std::vector<uint8_t> Control::Unsubscribe::bincodeSerialize() const {
        auto serializer = serde::BincodeSerializer();
        serde::Serializable<Control::Unsubscribe>::serialize(*this, serializer);
        return std::move(serializer).bytes();
    }

    inline Control::Unsubscribe Control::Unsubscribe::bincodeDeserialize(std::vector<uint8_t> input) {
        auto deserializer = serde::BincodeDeserializer(input);
        auto value = serde::Deserializable<Control::Unsubscribe>::deserialize(deserializer);
        if (deserializer.get_buffer_offset() < input.size()) {
            throw serde::deserialization_error("Some input bytes were not read");
        }
        return value;
    }

} // end of namespace oberon_messages

template <>
template <typename Serializer>
void serde::Serializable<oberon_messages::Control::Unsubscribe>::serialize(const oberon_messages::Control::Unsubscribe &obj, Serializer &serializer) {
    serde::Serializable<decltype(obj.id)>::serialize(obj.id, serializer);
}

template <>
template <typename Deserializer>
oberon_messages::Control::Unsubscribe serde::Deserializable<oberon_messages::Control::Unsubscribe>::deserialize(Deserializer &deserializer) {
    oberon_messages::Control::Unsubscribe obj;
    obj.id = serde::Deserializable<decltype(obj.id)>::deserialize(deserializer);
    return obj;
}

namespace oberon_messages {

    inline bool operator==(const Control::StatusRequest &lhs, const Control::StatusRequest &rhs) {
        return true;
    }

    inline std::vector<uint8_t> Control::StatusRequest::bincodeSerialize() const {
        auto serializer = serde::BincodeSerializer();
        serde::Serializable<Control::StatusRequest>::serialize(*this, serializer);
        return std::move(serializer).bytes();
    }

    inline Control::StatusRequest Control::StatusRequest::bincodeDeserialize(std::vector<uint8_t> input) {
        auto deserializer = serde::BincodeDeserializer(input);
        auto value = serde::Deserializable<Control::StatusRequest>::deserialize(deserializer);
        if (deserializer.get_buffer_offset() < input.size()) {
            throw serde::deserialization_error("Some input bytes were not read");
        }
        return value;
    }

} // end of namespace oberon_messages

template <>
template <typename Serializer>
void serde::Serializable<oberon_messages::Control::StatusRequest>::serialize(const oberon_messages::Control::StatusRequest &obj, Serializer &serializer) {
}

template <>
template <typename Deserializer>
oberon_messages::Control::StatusRequest serde::Deserializable<oberon_messages::Control::StatusRequest>::deserialize(Deserializer &deserializer) {
    oberon_messages::Control::StatusRequest obj;
    return obj;
}

namespace oberon_messages {

    inline bool operator==(const Control::Ping &lhs, const Control::Ping &rhs) {
        if (!(lhs.nonce == rhs.nonce)) { return false; }
        return true;
    }

    inline std::vector<uint8_t> Control::Ping::bincodeSerialize() const {
        auto serializer = serde::BincodeSerializer();
        serde::Serializable<Control::Ping>::serialize(*this, serializer);
        return std::move(serializer).bytes();
    }

    inline Control::Ping Control::Ping::bincodeDeserialize(std::vector<uint8_t> input) {
        auto deserializer = serde::BincodeDeserializer(input);
        auto value = serde::Deserializable<Control::Ping>::deserialize(deserializer);
        if (deserializer.get_buffer_offset() < input.size()) {
            throw serde::deserialization_error("Some input bytes were not read");
        }
        return value;
    }

} // end of namespace oberon_messages

template <>
template <typename Serializer>
void serde::Serializable<oberon_messages::Control::Ping>::serialize(const oberon_messages::Control::Ping &obj, Serializer &serializer) {
    serde::Serializable<decltype(obj.nonce)>::serialize(obj.nonce, serializer);
}

template <>
template <typename Deserializer>
oberon_messages::Control::Ping serde::Deserializable<oberon_messages::Control::Ping>::deserialize(Deserializer &deserializer) {
    oberon_messages::Control::Ping obj;
    obj.nonce = serde::Deserializable<decltype(obj.nonce)>::deserialize(deserializer);
    return obj;
}

namespace oberon_messages {

    inline bool operator==(const Control::Pong &lhs, const Control::Pong &rhs) {
        if (!(lhs.nonce == rhs.nonce)) { return false; }
        return true;
    }

    inline std::vector<uint8_t> Control::Pong::bincodeSerialize() const {
        auto serializer = serde::BincodeSerializer();
        serde::Serializable<Control::Pong>::serialize(*this, serializer);
        return std::move(serializer).bytes();
    }

    inline Control::Pong Control::Pong::bincodeDeserialize(std::vector<uint8_t> input) {
        auto deserializer = serde::BincodeDeserializer(input);
        auto value = serde::Deserializable<Control::Pong>::deserialize(deserializer);
        if (deserializer.get_buffer_offset() < input.size()) {
            throw serde::deserialization_error("Some input bytes were not read");
        }
        return value;
    }

} // end of namespace oberon_messages

template <>
template <typename Serializer>
void serde::Serializable<oberon_messages::Control::Pong>::serialize(const oberon_messages::Control::Pong &obj, Serializer &serializer) {
    serde::Serializable<decltype(obj.nonce)>::serialize(obj.nonce, serializer);
}

template <>
template <typename Deserializer>
oberon_messages::Control::Pong serde::Deserializable<oberon_messages::Control::Pong>::deserialize(Deserializer &deserializer) {
    oberon_messages::Control::Pong obj;
    obj.nonce = serde::Deserializable<decltype(obj.nonce)>::deserialize(deserializer);
    return obj;
}

namespace oberon_messages {

    inline bool operator==(const Control::DeliveryError &lhs, const Control::DeliveryError &rhs) {
        if (!(lhs.seq == rhs.seq)) { return false; }
        if (!(lhs.dest == rhs.dest)) { return false; }
        if (!(lhs.reason == rhs.reason)) { return false; }
        return true;
    }

    inline std::vector<uint8_t> Control::DeliveryError::bincodeSerialize() const {
        auto serializer = serde::BincodeSerializer();
        serde::Serializable<Control::DeliveryError>::serialize(*this, serializer);
        return std::move(serializer).bytes();
    }

    inline Control::DeliveryError Control::DeliveryError::bincodeDeserialize(std::vector<uint8_t> input) {
        auto deserializer = serde::BincodeDeserializer(input);
        auto value = serde::Deserializable<Control::DeliveryError>::deserialize(deserializer);
        if (deserializer.get_buffer_offset() < input.size()) {
            throw serde::deserialization_error("Some input bytes were not read");
        }
        return value;
    }

} // end of namespace oberon_messages

template <>
template <typename Serializer>
void serde::Serializable<oberon_messages::Control::DeliveryError>::serialize(const oberon_messages::Control::DeliveryError &obj, Serializer &serializer) {
    serde::Serializable<decltype(obj.seq)>::serialize(obj.seq, serializer);
    serde::Serializable<decltype(obj.dest)>::serialize(obj.dest, serializer);
    serde::Serializable<decltype(obj.reason)>::serialize(obj.reason, serializer);
}

template <>
template <typename Deserializer>
oberon_messages::Control::DeliveryError serde::Deserializable<oberon_messages::Control::DeliveryError>::deserialize(Deserializer &deserializer) {
    oberon_messages::Control::DeliveryError obj;
    obj.seq = serde::Deserializable<decltype(obj.seq)>::deserialize(deserializer);
    obj.dest = serde::Deserializable<decltype(obj.dest)>::deserialize(deserializer);
    obj.reason = serde::Deserializable<decltype(obj.reason)>::deserialize(deserializer);
    return obj;
}

namespace oberon_messages {

    inline bool operator==(const Control::Dropped &lhs, const Control::Dropped &rhs) {
        if (!(lhs.count == rhs.count)) { return false; }
        return true;
    }

    inline std::vector<uint8_t> Control::Dropped::bincodeSerialize() const {
        auto serializer = serde::BincodeSerializer();
        serde::Serializable<Control::Dropped>::serialize(*this, serializer);
        return std::move(serializer).bytes();
    }

    inline Control::Dropped Control::Dropped::bincodeDeserialize(std::vector<uint8_t> input) {
        auto deserializer = serde::BincodeDeserializer(input);
        auto value = serde::Deserializable<Control::Dropped>::deserialize(deserializer);
        if (deserializer.get_buffer_offset() < input.size()) {
            throw serde::deserialization_error("Some input bytes were not read");
        }
        return value;
    }

} // end of namespace oberon_messages

template <>
template <typename Serializer>
void serde::Serializable<oberon_messages::Control::Dropped>::serialize(const oberon_messages::Control::Dropped &obj, Serializer &serializer) {
    serde::Serializable<decltype(obj.count)>::serialize(obj.count, serializer);
}

template <>
template <typename Deserializer>
oberon_messages::Control::Dropped serde::Deserializable<oberon_messages::Control::Dropped>::deserialize(Deserializer &deserializer) {
    oberon_messages::Control::Dropped obj;
    obj.count = serde::Deserializable<decltype(obj.count)>::deserialize(deserializer);
    return obj;
}

namespace oberon_messages {

    inline bool operator==(const Control::PingTimeout &lhs, const Control::PingTimeout &rhs) {
        if (!(lhs.ms == rhs.ms)) { return false; }
        return true;
    }

    inline std::vector<uint8_t> Control::PingTimeout::bincodeSerialize() const {
        auto serializer = serde::BincodeSerializer();
        serde::Serializable<Control::PingTimeout>::serialize(*this, serializer);
        return std::move(serializer).bytes();
    }

    inline Control::PingTimeout Control::PingTimeout::bincodeDeserialize(std::vector<uint8_t> input) {
        auto deserializer = serde::BincodeDeserializer(input);
        auto value = serde::Deserializable<Control::PingTimeout>::deserialize(deserializer);
        if (deserializer.get_buffer_offset() < input.size()) {
            throw serde::deserialization_error("Some input bytes were not read");
        }
        return value;
    }

} // end of namespace oberon_messages

template <>
template <typename Serializer>
void serde::Serializable<oberon_messages::Control::PingTimeout>::serialize(const oberon_messages::Control::PingTimeout &obj, Serializer &serializer) {
    serde::Serializable<decltype(obj.ms)>::serialize(obj.ms, serializer);
}

template <>
template <typename Deserializer>
oberon_messages::Control::PingTimeout serde::Deserializable<oberon_messages::Control::PingTimeout>::deserialize(Deserializer &deserializer) {
    oberon_messages::Control::PingTimeout obj;
    obj.ms = serde::Deserializable<decltype(obj.ms)>::deserialize(deserializer);
    return obj;
}

namespace oberon_messages {

    inline bool operator==(const Control::Discarded &lhs, const Control::Discarded &rhs) {
        if (!(lhs.count == rhs.count)) { return false; }
        if (!(lhs.at == rhs.at)) { return false; }
        return true;
    }

    inline std::vector<uint8_t> Control::Discarded::bincodeSerialize() const {
        auto serializer = serde::BincodeSerializer();
        serde::Serializable<Control::Discarded>::serialize(*this, serializer);
        return std::move(serializer).bytes();
    }

    inline Control::Discarded Control::Discarded::bincodeDeserialize(std::vector<uint8_t> input) {
        auto deserializer = serde::BincodeDeserializer(input);
        auto value = serde::Deserializable<Control::Discarded>::deserialize(deserializer);
        if (deserializer.get_buffer_offset() < input.size()) {
            throw serde::deserialization_error("Some input bytes were not read");
        }
        return value;
    }

} // end of namespace oberon_messages

template <>
template <typename Serializer>
void serde::Serializable<oberon_messages::Control::Discarded>::serialize(const oberon_messages::Control::Discarded &obj, Serializer &serializer) {
    serde::Serializable<decltype(obj.count)>::serialize(obj.count, serializer);
    serde::Serializable<decltype(obj.at)>::serialize(obj.at, serializer);
}

template <>
template <typename Deserializer>
oberon_messages::Control::Discarded serde::Deserializable<oberon_messages::Control::Discarded>::deserialize(Deserializer &deserializer) {
    oberon_messages::Control::Discarded obj;
    obj.count = serde::Deserializable<decltype(obj.count)>::deserialize(deserializer);
    obj.at = serde::Deserializable<decltype(obj.at)>::deserialize(deserializer);
    return obj;
}

namespace oberon_messages {

    inline bool operator==(const Depth &lhs, const Depth &rhs) {
        if (!(lhs.depth == rhs.depth)) { return false; }
        if (!(lhs.sigma == rhs.sigma)) { return false; }
        return true;
    }

    inline std::vector<uint8_t> Depth::bincodeSerialize() const {
        auto serializer = serde::BincodeSerializer();
        serde::Serializable<Depth>::serialize(*this, serializer);
        return std::move(serializer).bytes();
    }

    inline Depth Depth::bincodeDeserialize(std::vector<uint8_t> input) {
        auto deserializer = serde::BincodeDeserializer(input);
        auto value = serde::Deserializable<Depth>::deserialize(deserializer);
        if (deserializer.get_buffer_offset() < input.size()) {
            throw serde::deserialization_error("Some input bytes were not read");
        }
        return value;
    }

} // end of namespace oberon_messages

template <>
template <typename Serializer>
void serde::Serializable<oberon_messages::Depth>::serialize(const oberon_messages::Depth &obj, Serializer &serializer) {
    serializer.increase_container_depth();
    serde::Serializable<decltype(obj.depth)>::serialize(obj.depth, serializer);
    serde::Serializable<decltype(obj.sigma)>::serialize(obj.sigma, serializer);
    serializer.decrease_container_depth();
}

template <>
template <typename Deserializer>
oberon_messages::Depth serde::Deserializable<oberon_messages::Depth>::deserialize(Deserializer &deserializer) {
    deserializer.increase_container_depth();
    oberon_messages::Depth obj;
    obj.depth = serde::Deserializable<decltype(obj.depth)>::deserialize(deserializer);
    obj.sigma = serde::Deserializable<decltype(obj.sigma)>::deserialize(deserializer);
    deserializer.decrease_container_depth();
    return obj;
}

namespace oberon_messages {

    inline bool operator==(const Header &lhs, const Header &rhs) {
        if (!(lhs.name == rhs.name)) { return false; }
        if (!(lhs.source == rhs.source)) { return false; }
        if (!(lhs.dest == rhs.dest)) { return false; }
        if (!(lhs.seq == rhs.seq)) { return false; }
        if (!(lhs.stamp == rhs.stamp)) { return false; }
        if (!(lhs.schema == rhs.schema)) { return false; }
        return true;
    }

    inline std::vector<uint8_t> Header::bincodeSerialize() const {
        auto serializer = serde::BincodeSerializer();
        serde::Serializable<Header>::serialize(*this, serializer);
        return std::move(serializer).bytes();
    }

    inline Header Header::bincodeDeserialize(std::vector<uint8_t> input) {
        auto deserializer = serde::BincodeDeserializer(input);
        auto value = serde::Deserializable<Header>::deserialize(deserializer);
        if (deserializer.get_buffer_offset() < input.size()) {
            throw serde::deserialization_error("Some input bytes were not read");
        }
        return value;
    }

} // end of namespace oberon_messages

template <>
template <typename Serializer>
void serde::Serializable<oberon_messages::Header>::serialize(const oberon_messages::Header &obj, Serializer &serializer) {
    serializer.increase_container_depth();
    serde::Serializable<decltype(obj.name)>::serialize(obj.name, serializer);
    serde::Serializable<decltype(obj.source)>::serialize(obj.source, serializer);
    serde::Serializable<decltype(obj.dest)>::serialize(obj.dest, serializer);
    serde::Serializable<decltype(obj.seq)>::serialize(obj.seq, serializer);
    serde::Serializable<decltype(obj.stamp)>::serialize(obj.stamp, serializer);
    serde::Serializable<decltype(obj.schema)>::serialize(obj.schema, serializer);
    serializer.decrease_container_depth();
}

template <>
template <typename Deserializer>
oberon_messages::Header serde::Deserializable<oberon_messages::Header>::deserialize(Deserializer &deserializer) {
    deserializer.increase_container_depth();
    oberon_messages::Header obj;
    obj.name = serde::Deserializable<decltype(obj.name)>::deserialize(deserializer);
    obj.source = serde::Deserializable<decltype(obj.source)>::deserialize(deserializer);
    obj.dest = serde::Deserializable<decltype(obj.dest)>::deserialize(deserializer);
    obj.seq = serde::Deserializable<decltype(obj.seq)>::deserialize(deserializer);
    obj.stamp = serde::Deserializable<decltype(obj.stamp)>::deserialize(deserializer);
    obj.schema = serde::Deserializable<decltype(obj.schema)>::deserialize(deserializer);
    deserializer.decrease_container_depth();
    return obj;
}

namespace oberon_messages {

    inline bool operator==(const Heading &lhs, const Heading &rhs) {
        if (!(lhs.heading == rhs.heading)) { return false; }
        if (!(lhs.sigma == rhs.sigma)) { return false; }
        return true;
    }

    inline std::vector<uint8_t> Heading::bincodeSerialize() const {
        auto serializer = serde::BincodeSerializer();
        serde::Serializable<Heading>::serialize(*this, serializer);
        return std::move(serializer).bytes();
    }

    inline Heading Heading::bincodeDeserialize(std::vector<uint8_t> input) {
        auto deserializer = serde::BincodeDeserializer(input);
        auto value = serde::Deserializable<Heading>::deserialize(deserializer);
        if (deserializer.get_buffer_offset() < input.size()) {
            throw serde::deserialization_error("Some input bytes were not read");
        }
        return value;
    }

} // end of namespace oberon_messages

template <>
template <typename Serializer>
void serde::Serializable<oberon_messages::Heading>::serialize(const oberon_messages::Heading &obj, Serializer &serializer) {
    serializer.increase_container_depth();
    serde::Serializable<decltype(obj.heading)>::serialize(obj.heading, serializer);
    serde::Serializable<decltype(obj.sigma)>::serialize(obj.sigma, serializer);
    serializer.decrease_container_depth();
}

template <>
template <typename Deserializer>
oberon_messages::Heading serde::Deserializable<oberon_messages::Heading>::deserialize(Deserializer &deserializer) {
    deserializer.increase_container_depth();
    oberon_messages::Heading obj;
    obj.heading = serde::Deserializable<decltype(obj.heading)>::deserialize(deserializer);
    obj.sigma = serde::Deserializable<decltype(obj.sigma)>::deserialize(deserializer);
    deserializer.decrease_container_depth();
    return obj;
}

namespace oberon_messages {

    inline bool operator==(const Hello &lhs, const Hello &rhs) {
        if (!(lhs.name == rhs.name)) { return false; }
        if (!(lhs.version == rhs.version)) { return false; }
        if (!(lhs.token == rhs.token)) { return false; }
        if (!(lhs.replay == rhs.replay)) { return false; }
        if (!(lhs.queue_frames == rhs.queue_frames)) { return false; }
        if (!(lhs.queue_bytes == rhs.queue_bytes)) { return false; }
        if (!(lhs.overflow == rhs.overflow)) { return false; }
        return true;
    }

    inline std::vector<uint8_t> Hello::bincodeSerialize() const {
        auto serializer = serde::BincodeSerializer();
        serde::Serializable<Hello>::serialize(*this, serializer);
        return std::move(serializer).bytes();
    }

    inline Hello Hello::bincodeDeserialize(std::vector<uint8_t> input) {
        auto deserializer = serde::BincodeDeserializer(input);
        auto value = serde::Deserializable<Hello>::deserialize(deserializer);
        if (deserializer.get_buffer_offset() < input.size()) {
            throw serde::deserialization_error("Some input bytes were not read");
        }
        return value;
    }

} // end of namespace oberon_messages

template <>
template <typename Serializer>
void serde::Serializable<oberon_messages::Hello>::serialize(const oberon_messages::Hello &obj, Serializer &serializer) {
    serializer.increase_container_depth();
    serde::Serializable<decltype(obj.name)>::serialize(obj.name, serializer);
    serde::Serializable<decltype(obj.version)>::serialize(obj.version, serializer);
    serde::Serializable<decltype(obj.token)>::serialize(obj.token, serializer);
    serde::Serializable<decltype(obj.replay)>::serialize(obj.replay, serializer);
    serde::Serializable<decltype(obj.queue_frames)>::serialize(obj.queue_frames, serializer);
    serde::Serializable<decltype(obj.queue_bytes)>::serialize(obj.queue_bytes, serializer);
    serde::Serializable<decltype(obj.overflow)>::serialize(obj.overflow, serializer);
    serializer.decrease_container_depth();
}

template <>
template <typename Deserializer>
oberon_messages::Hello serde::Deserializable<oberon_messages::Hello>::deserialize(Deserializer &deserializer) {
    deserializer.increase_container_depth();
    oberon_messages::Hello obj;
    obj.name = serde::Deserializable<decltype(obj.name)>::deserialize(deserializer);
    obj.version = serde::Deserializable<decltype(obj.version)>::deserialize(deserializer);
    obj.token = serde::Deserializable<decltype(obj.token)>::deserialize(deserializer);
    obj.replay = serde::Deserializable<decltype(obj.replay)>::deserialize(deserializer);
    obj.queue_frames = serde::Deserializable<decltype(obj.queue_frames)>::deserialize(deserializer);
    obj.queue_bytes = serde::Deserializable<decltype(obj.queue_bytes)>::deserialize(deserializer);
    obj.overflow = serde::Deserializable<decltype(obj.overflow)>::deserialize(deserializer);
    deserializer.decrease_container_depth();
    return obj;
}

namespace oberon_messages {

    inline bool operator==(const HelloReply &lhs, const HelloReply &rhs) {
        if (!(lhs.value == rhs.value)) { return false; }
        return true;
    }

    inline std::vector<uint8_t> HelloReply::bincodeSerialize() const {
        auto serializer = serde::BincodeSerializer();
        serde::Serializable<HelloReply>::serialize(*this, serializer);
        return std::move(serializer).bytes();
    }

    inline HelloReply HelloReply::bincodeDeserialize(std::vector<uint8_t> input) {
        auto deserializer = serde::BincodeDeserializer(input);
        auto value = serde::Deserializable<HelloReply>::deserialize(deserializer);
        if (deserializer.get_buffer_offset() < input.size()) {
            throw serde::deserialization_error("Some input bytes were not read");
        }
        return value;
    }

} // end of namespace oberon_messages

template <>
template <typename Serializer>
void serde::Serializable<oberon_messages::HelloReply>::serialize(const oberon_messages::HelloReply &obj, Serializer &serializer) {
    serializer.increase_container_depth();
    serde::Serializable<decltype(obj.value)>::serialize(obj.value, serializer);
    serializer.decrease_container_depth();
}

template <>
template <typename Deserializer>
oberon_messages::HelloReply serde::Deserializable<oberon_messages::HelloReply>::deserialize(Deserializer &deserializer) {
    deserializer.increase_container_depth();
    oberon_messages::HelloReply obj;
    obj.value = serde::Deserializable<decltype(obj.value)>::deserialize(deserializer);
    deserializer.decrease_container_depth();
    return obj;
}

namespace oberon_messages {

    inline bool operator==(const HelloReply::Welcome &lhs, const HelloReply::Welcome &rhs) {
        if (!(lhs.hub_version == rhs.hub_version)) { return false; }
        if (!(lhs.max_frame == rhs.max_frame)) { return false; }
        if (!(lhs.ping_interval_ms == rhs.ping_interval_ms)) { return false; }
        return true;
    }

    inline std::vector<uint8_t> HelloReply::Welcome::bincodeSerialize() const {
        auto serializer = serde::BincodeSerializer();
        serde::Serializable<HelloReply::Welcome>::serialize(*this, serializer);
        return std::move(serializer).bytes();
    }

    inline HelloReply::Welcome HelloReply::Welcome::bincodeDeserialize(std::vector<uint8_t> input) {
        auto deserializer = serde::BincodeDeserializer(input);
        auto value = serde::Deserializable<HelloReply::Welcome>::deserialize(deserializer);
        if (deserializer.get_buffer_offset() < input.size()) {
            throw serde::deserialization_error("Some input bytes were not read");
        }
        return value;
    }

} // end of namespace oberon_messages

template <>
template <typename Serializer>
void serde::Serializable<oberon_messages::HelloReply::Welcome>::serialize(const oberon_messages::HelloReply::Welcome &obj, Serializer &serializer) {
    serde::Serializable<decltype(obj.hub_version)>::serialize(obj.hub_version, serializer);
    serde::Serializable<decltype(obj.max_frame)>::serialize(obj.max_frame, serializer);
    serde::Serializable<decltype(obj.ping_interval_ms)>::serialize(obj.ping_interval_ms, serializer);
}

template <>
template <typename Deserializer>
oberon_messages::HelloReply::Welcome serde::Deserializable<oberon_messages::HelloReply::Welcome>::deserialize(Deserializer &deserializer) {
    oberon_messages::HelloReply::Welcome obj;
    obj.hub_version = serde::Deserializable<decltype(obj.hub_version)>::deserialize(deserializer);
    obj.max_frame = serde::Deserializable<decltype(obj.max_frame)>::deserialize(deserializer);
    obj.ping_interval_ms = serde::Deserializable<decltype(obj.ping_interval_ms)>::deserialize(deserializer);
    return obj;
}

namespace oberon_messages {

    inline bool operator==(const HelloReply::Refused &lhs, const HelloReply::Refused &rhs) {
        if (!(lhs.reason == rhs.reason)) { return false; }
        if (!(lhs.message == rhs.message)) { return false; }
        return true;
    }

    inline std::vector<uint8_t> HelloReply::Refused::bincodeSerialize() const {
        auto serializer = serde::BincodeSerializer();
        serde::Serializable<HelloReply::Refused>::serialize(*this, serializer);
        return std::move(serializer).bytes();
    }

    inline HelloReply::Refused HelloReply::Refused::bincodeDeserialize(std::vector<uint8_t> input) {
        auto deserializer = serde::BincodeDeserializer(input);
        auto value = serde::Deserializable<HelloReply::Refused>::deserialize(deserializer);
        if (deserializer.get_buffer_offset() < input.size()) {
            throw serde::deserialization_error("Some input bytes were not read");
        }
        return value;
    }

} // end of namespace oberon_messages

template <>
template <typename Serializer>
void serde::Serializable<oberon_messages::HelloReply::Refused>::serialize(const oberon_messages::HelloReply::Refused &obj, Serializer &serializer) {
    serde::Serializable<decltype(obj.reason)>::serialize(obj.reason, serializer);
    serde::Serializable<decltype(obj.message)>::serialize(obj.message, serializer);
}

template <>
template <typename Deserializer>
oberon_messages::HelloReply::Refused serde::Deserializable<oberon_messages::HelloReply::Refused>::deserialize(Deserializer &deserializer) {
    oberon_messages::HelloReply::Refused obj;
    obj.reason = serde::Deserializable<decltype(obj.reason)>::deserialize(deserializer);
    obj.message = serde::Deserializable<decltype(obj.message)>::deserialize(deserializer);
    return obj;
}

namespace oberon_messages {

    inline bool operator==(const HubProcessJoined &lhs, const HubProcessJoined &rhs) {
        if (!(lhs.name == rhs.name)) { return false; }
        if (!(lhs.address == rhs.address)) { return false; }
        if (!(lhs.version == rhs.version)) { return false; }
        if (!(lhs.since == rhs.since)) { return false; }
        if (!(lhs.replay == rhs.replay)) { return false; }
        return true;
    }

    inline std::vector<uint8_t> HubProcessJoined::bincodeSerialize() const {
        auto serializer = serde::BincodeSerializer();
        serde::Serializable<HubProcessJoined>::serialize(*this, serializer);
        return std::move(serializer).bytes();
    }

    inline HubProcessJoined HubProcessJoined::bincodeDeserialize(std::vector<uint8_t> input) {
        auto deserializer = serde::BincodeDeserializer(input);
        auto value = serde::Deserializable<HubProcessJoined>::deserialize(deserializer);
        if (deserializer.get_buffer_offset() < input.size()) {
            throw serde::deserialization_error("Some input bytes were not read");
        }
        return value;
    }

} // end of namespace oberon_messages

template <>
template <typename Serializer>
void serde::Serializable<oberon_messages::HubProcessJoined>::serialize(const oberon_messages::HubProcessJoined &obj, Serializer &serializer) {
    serializer.increase_container_depth();
    serde::Serializable<decltype(obj.name)>::serialize(obj.name, serializer);
    serde::Serializable<decltype(obj.address)>::serialize(obj.address, serializer);
    serde::Serializable<decltype(obj.version)>::serialize(obj.version, serializer);
    serde::Serializable<decltype(obj.since)>::serialize(obj.since, serializer);
    serde::Serializable<decltype(obj.replay)>::serialize(obj.replay, serializer);
    serializer.decrease_container_depth();
}

template <>
template <typename Deserializer>
oberon_messages::HubProcessJoined serde::Deserializable<oberon_messages::HubProcessJoined>::deserialize(Deserializer &deserializer) {
    deserializer.increase_container_depth();
    oberon_messages::HubProcessJoined obj;
    obj.name = serde::Deserializable<decltype(obj.name)>::deserialize(deserializer);
    obj.address = serde::Deserializable<decltype(obj.address)>::deserialize(deserializer);
    obj.version = serde::Deserializable<decltype(obj.version)>::deserialize(deserializer);
    obj.since = serde::Deserializable<decltype(obj.since)>::deserialize(deserializer);
    obj.replay = serde::Deserializable<decltype(obj.replay)>::deserialize(deserializer);
    deserializer.decrease_container_depth();
    return obj;
}

namespace oberon_messages {

    inline bool operator==(const HubProcessLeft &lhs, const HubProcessLeft &rhs) {
        if (!(lhs.name == rhs.name)) { return false; }
        if (!(lhs.address == rhs.address)) { return false; }
        if (!(lhs.reason == rhs.reason)) { return false; }
        return true;
    }

    inline std::vector<uint8_t> HubProcessLeft::bincodeSerialize() const {
        auto serializer = serde::BincodeSerializer();
        serde::Serializable<HubProcessLeft>::serialize(*this, serializer);
        return std::move(serializer).bytes();
    }

    inline HubProcessLeft HubProcessLeft::bincodeDeserialize(std::vector<uint8_t> input) {
        auto deserializer = serde::BincodeDeserializer(input);
        auto value = serde::Deserializable<HubProcessLeft>::deserialize(deserializer);
        if (deserializer.get_buffer_offset() < input.size()) {
            throw serde::deserialization_error("Some input bytes were not read");
        }
        return value;
    }

} // end of namespace oberon_messages

template <>
template <typename Serializer>
void serde::Serializable<oberon_messages::HubProcessLeft>::serialize(const oberon_messages::HubProcessLeft &obj, Serializer &serializer) {
    serializer.increase_container_depth();
    serde::Serializable<decltype(obj.name)>::serialize(obj.name, serializer);
    serde::Serializable<decltype(obj.address)>::serialize(obj.address, serializer);
    serde::Serializable<decltype(obj.reason)>::serialize(obj.reason, serializer);
    serializer.decrease_container_depth();
}

template <>
template <typename Deserializer>
oberon_messages::HubProcessLeft serde::Deserializable<oberon_messages::HubProcessLeft>::deserialize(Deserializer &deserializer) {
    deserializer.increase_container_depth();
    oberon_messages::HubProcessLeft obj;
    obj.name = serde::Deserializable<decltype(obj.name)>::deserialize(deserializer);
    obj.address = serde::Deserializable<decltype(obj.address)>::deserialize(deserializer);
    obj.reason = serde::Deserializable<decltype(obj.reason)>::deserialize(deserializer);
    deserializer.decrease_container_depth();
    return obj;
}

namespace oberon_messages {

    inline bool operator==(const HubStatus &lhs, const HubStatus &rhs) {
        if (!(lhs.hub_version == rhs.hub_version)) { return false; }
        if (!(lhs.listen == rhs.listen)) { return false; }
        if (!(lhs.started == rhs.started)) { return false; }
        if (!(lhs.now == rhs.now)) { return false; }
        if (!(lhs.processes == rhs.processes)) { return false; }
        if (!(lhs.frames_routed == rhs.frames_routed)) { return false; }
        if (!(lhs.recent_incidents == rhs.recent_incidents)) { return false; }
        return true;
    }

    inline std::vector<uint8_t> HubStatus::bincodeSerialize() const {
        auto serializer = serde::BincodeSerializer();
        serde::Serializable<HubStatus>::serialize(*this, serializer);
        return std::move(serializer).bytes();
    }

    inline HubStatus HubStatus::bincodeDeserialize(std::vector<uint8_t> input) {
        auto deserializer = serde::BincodeDeserializer(input);
        auto value = serde::Deserializable<HubStatus>::deserialize(deserializer);
        if (deserializer.get_buffer_offset() < input.size()) {
            throw serde::deserialization_error("Some input bytes were not read");
        }
        return value;
    }

} // end of namespace oberon_messages

template <>
template <typename Serializer>
void serde::Serializable<oberon_messages::HubStatus>::serialize(const oberon_messages::HubStatus &obj, Serializer &serializer) {
    serializer.increase_container_depth();
    serde::Serializable<decltype(obj.hub_version)>::serialize(obj.hub_version, serializer);
    serde::Serializable<decltype(obj.listen)>::serialize(obj.listen, serializer);
    serde::Serializable<decltype(obj.started)>::serialize(obj.started, serializer);
    serde::Serializable<decltype(obj.now)>::serialize(obj.now, serializer);
    serde::Serializable<decltype(obj.processes)>::serialize(obj.processes, serializer);
    serde::Serializable<decltype(obj.frames_routed)>::serialize(obj.frames_routed, serializer);
    serde::Serializable<decltype(obj.recent_incidents)>::serialize(obj.recent_incidents, serializer);
    serializer.decrease_container_depth();
}

template <>
template <typename Deserializer>
oberon_messages::HubStatus serde::Deserializable<oberon_messages::HubStatus>::deserialize(Deserializer &deserializer) {
    deserializer.increase_container_depth();
    oberon_messages::HubStatus obj;
    obj.hub_version = serde::Deserializable<decltype(obj.hub_version)>::deserialize(deserializer);
    obj.listen = serde::Deserializable<decltype(obj.listen)>::deserialize(deserializer);
    obj.started = serde::Deserializable<decltype(obj.started)>::deserialize(deserializer);
    obj.now = serde::Deserializable<decltype(obj.now)>::deserialize(deserializer);
    obj.processes = serde::Deserializable<decltype(obj.processes)>::deserialize(deserializer);
    obj.frames_routed = serde::Deserializable<decltype(obj.frames_routed)>::deserialize(deserializer);
    obj.recent_incidents = serde::Deserializable<decltype(obj.recent_incidents)>::deserialize(deserializer);
    deserializer.decrease_container_depth();
    return obj;
}

namespace oberon_messages {

    inline bool operator==(const KeyValues &lhs, const KeyValues &rhs) {
        if (!(lhs.fields == rhs.fields)) { return false; }
        return true;
    }

    inline std::vector<uint8_t> KeyValues::bincodeSerialize() const {
        auto serializer = serde::BincodeSerializer();
        serde::Serializable<KeyValues>::serialize(*this, serializer);
        return std::move(serializer).bytes();
    }

    inline KeyValues KeyValues::bincodeDeserialize(std::vector<uint8_t> input) {
        auto deserializer = serde::BincodeDeserializer(input);
        auto value = serde::Deserializable<KeyValues>::deserialize(deserializer);
        if (deserializer.get_buffer_offset() < input.size()) {
            throw serde::deserialization_error("Some input bytes were not read");
        }
        return value;
    }

} // end of namespace oberon_messages

template <>
template <typename Serializer>
void serde::Serializable<oberon_messages::KeyValues>::serialize(const oberon_messages::KeyValues &obj, Serializer &serializer) {
    serializer.increase_container_depth();
    serde::Serializable<decltype(obj.fields)>::serialize(obj.fields, serializer);
    serializer.decrease_container_depth();
}

template <>
template <typename Deserializer>
oberon_messages::KeyValues serde::Deserializable<oberon_messages::KeyValues>::deserialize(Deserializer &deserializer) {
    deserializer.increase_container_depth();
    oberon_messages::KeyValues obj;
    obj.fields = serde::Deserializable<decltype(obj.fields)>::deserialize(deserializer);
    deserializer.decrease_container_depth();
    return obj;
}

namespace oberon_messages {

    inline bool operator==(const LandmarkObs &lhs, const LandmarkObs &rhs) {
        if (!(lhs.range == rhs.range)) { return false; }
        if (!(lhs.bearing == rhs.bearing)) { return false; }
        if (!(lhs.sigma_range == rhs.sigma_range)) { return false; }
        if (!(lhs.sigma_bearing == rhs.sigma_bearing)) { return false; }
        if (!(lhs.heading == rhs.heading)) { return false; }
        if (!(lhs.sigma_heading == rhs.sigma_heading)) { return false; }
        if (!(lhs.label == rhs.label)) { return false; }
        if (!(lhs.stamp == rhs.stamp)) { return false; }
        return true;
    }

    inline std::vector<uint8_t> LandmarkObs::bincodeSerialize() const {
        auto serializer = serde::BincodeSerializer();
        serde::Serializable<LandmarkObs>::serialize(*this, serializer);
        return std::move(serializer).bytes();
    }

    inline LandmarkObs LandmarkObs::bincodeDeserialize(std::vector<uint8_t> input) {
        auto deserializer = serde::BincodeDeserializer(input);
        auto value = serde::Deserializable<LandmarkObs>::deserialize(deserializer);
        if (deserializer.get_buffer_offset() < input.size()) {
            throw serde::deserialization_error("Some input bytes were not read");
        }
        return value;
    }

} // end of namespace oberon_messages

template <>
template <typename Serializer>
void serde::Serializable<oberon_messages::LandmarkObs>::serialize(const oberon_messages::LandmarkObs &obj, Serializer &serializer) {
    serializer.increase_container_depth();
    serde::Serializable<decltype(obj.range)>::serialize(obj.range, serializer);
    serde::Serializable<decltype(obj.bearing)>::serialize(obj.bearing, serializer);
    serde::Serializable<decltype(obj.sigma_range)>::serialize(obj.sigma_range, serializer);
    serde::Serializable<decltype(obj.sigma_bearing)>::serialize(obj.sigma_bearing, serializer);
    serde::Serializable<decltype(obj.heading)>::serialize(obj.heading, serializer);
    serde::Serializable<decltype(obj.sigma_heading)>::serialize(obj.sigma_heading, serializer);
    serde::Serializable<decltype(obj.label)>::serialize(obj.label, serializer);
    serde::Serializable<decltype(obj.stamp)>::serialize(obj.stamp, serializer);
    serializer.decrease_container_depth();
}

template <>
template <typename Deserializer>
oberon_messages::LandmarkObs serde::Deserializable<oberon_messages::LandmarkObs>::deserialize(Deserializer &deserializer) {
    deserializer.increase_container_depth();
    oberon_messages::LandmarkObs obj;
    obj.range = serde::Deserializable<decltype(obj.range)>::deserialize(deserializer);
    obj.bearing = serde::Deserializable<decltype(obj.bearing)>::deserialize(deserializer);
    obj.sigma_range = serde::Deserializable<decltype(obj.sigma_range)>::deserialize(deserializer);
    obj.sigma_bearing = serde::Deserializable<decltype(obj.sigma_bearing)>::deserialize(deserializer);
    obj.heading = serde::Deserializable<decltype(obj.heading)>::deserialize(deserializer);
    obj.sigma_heading = serde::Deserializable<decltype(obj.sigma_heading)>::deserialize(deserializer);
    obj.label = serde::Deserializable<decltype(obj.label)>::deserialize(deserializer);
    obj.stamp = serde::Deserializable<decltype(obj.stamp)>::deserialize(deserializer);
    deserializer.decrease_container_depth();
    return obj;
}

namespace oberon_messages {

    inline bool operator==(const LandmarkObsV1 &lhs, const LandmarkObsV1 &rhs) {
        if (!(lhs.range == rhs.range)) { return false; }
        if (!(lhs.bearing == rhs.bearing)) { return false; }
        if (!(lhs.sigma_range == rhs.sigma_range)) { return false; }
        if (!(lhs.sigma_bearing == rhs.sigma_bearing)) { return false; }
        if (!(lhs.heading == rhs.heading)) { return false; }
        if (!(lhs.sigma_heading == rhs.sigma_heading)) { return false; }
        if (!(lhs.label == rhs.label)) { return false; }
        return true;
    }

    inline std::vector<uint8_t> LandmarkObsV1::bincodeSerialize() const {
        auto serializer = serde::BincodeSerializer();
        serde::Serializable<LandmarkObsV1>::serialize(*this, serializer);
        return std::move(serializer).bytes();
    }

    inline LandmarkObsV1 LandmarkObsV1::bincodeDeserialize(std::vector<uint8_t> input) {
        auto deserializer = serde::BincodeDeserializer(input);
        auto value = serde::Deserializable<LandmarkObsV1>::deserialize(deserializer);
        if (deserializer.get_buffer_offset() < input.size()) {
            throw serde::deserialization_error("Some input bytes were not read");
        }
        return value;
    }

} // end of namespace oberon_messages

template <>
template <typename Serializer>
void serde::Serializable<oberon_messages::LandmarkObsV1>::serialize(const oberon_messages::LandmarkObsV1 &obj, Serializer &serializer) {
    serializer.increase_container_depth();
    serde::Serializable<decltype(obj.range)>::serialize(obj.range, serializer);
    serde::Serializable<decltype(obj.bearing)>::serialize(obj.bearing, serializer);
    serde::Serializable<decltype(obj.sigma_range)>::serialize(obj.sigma_range, serializer);
    serde::Serializable<decltype(obj.sigma_bearing)>::serialize(obj.sigma_bearing, serializer);
    serde::Serializable<decltype(obj.heading)>::serialize(obj.heading, serializer);
    serde::Serializable<decltype(obj.sigma_heading)>::serialize(obj.sigma_heading, serializer);
    serde::Serializable<decltype(obj.label)>::serialize(obj.label, serializer);
    serializer.decrease_container_depth();
}

template <>
template <typename Deserializer>
oberon_messages::LandmarkObsV1 serde::Deserializable<oberon_messages::LandmarkObsV1>::deserialize(Deserializer &deserializer) {
    deserializer.increase_container_depth();
    oberon_messages::LandmarkObsV1 obj;
    obj.range = serde::Deserializable<decltype(obj.range)>::deserialize(deserializer);
    obj.bearing = serde::Deserializable<decltype(obj.bearing)>::deserialize(deserializer);
    obj.sigma_range = serde::Deserializable<decltype(obj.sigma_range)>::deserialize(deserializer);
    obj.sigma_bearing = serde::Deserializable<decltype(obj.sigma_bearing)>::deserialize(deserializer);
    obj.heading = serde::Deserializable<decltype(obj.heading)>::deserialize(deserializer);
    obj.sigma_heading = serde::Deserializable<decltype(obj.sigma_heading)>::deserialize(deserializer);
    obj.label = serde::Deserializable<decltype(obj.label)>::deserialize(deserializer);
    deserializer.decrease_container_depth();
    return obj;
}

namespace oberon_messages {

    inline bool operator==(const LinkIncident &lhs, const LinkIncident &rhs) {
        if (!(lhs.at == rhs.at)) { return false; }
        if (!(lhs.process == rhs.process)) { return false; }
        if (!(lhs.address == rhs.address)) { return false; }
        if (!(lhs.reason == rhs.reason)) { return false; }
        return true;
    }

    inline std::vector<uint8_t> LinkIncident::bincodeSerialize() const {
        auto serializer = serde::BincodeSerializer();
        serde::Serializable<LinkIncident>::serialize(*this, serializer);
        return std::move(serializer).bytes();
    }

    inline LinkIncident LinkIncident::bincodeDeserialize(std::vector<uint8_t> input) {
        auto deserializer = serde::BincodeDeserializer(input);
        auto value = serde::Deserializable<LinkIncident>::deserialize(deserializer);
        if (deserializer.get_buffer_offset() < input.size()) {
            throw serde::deserialization_error("Some input bytes were not read");
        }
        return value;
    }

} // end of namespace oberon_messages

template <>
template <typename Serializer>
void serde::Serializable<oberon_messages::LinkIncident>::serialize(const oberon_messages::LinkIncident &obj, Serializer &serializer) {
    serializer.increase_container_depth();
    serde::Serializable<decltype(obj.at)>::serialize(obj.at, serializer);
    serde::Serializable<decltype(obj.process)>::serialize(obj.process, serializer);
    serde::Serializable<decltype(obj.address)>::serialize(obj.address, serializer);
    serde::Serializable<decltype(obj.reason)>::serialize(obj.reason, serializer);
    serializer.decrease_container_depth();
}

template <>
template <typename Deserializer>
oberon_messages::LinkIncident serde::Deserializable<oberon_messages::LinkIncident>::deserialize(Deserializer &deserializer) {
    deserializer.increase_container_depth();
    oberon_messages::LinkIncident obj;
    obj.at = serde::Deserializable<decltype(obj.at)>::deserialize(deserializer);
    obj.process = serde::Deserializable<decltype(obj.process)>::deserialize(deserializer);
    obj.address = serde::Deserializable<decltype(obj.address)>::deserialize(deserializer);
    obj.reason = serde::Deserializable<decltype(obj.reason)>::deserialize(deserializer);
    deserializer.decrease_container_depth();
    return obj;
}

namespace oberon_messages {

    inline bool operator==(const LoggerStatus &lhs, const LoggerStatus &rhs) {
        if (!(lhs.file == rhs.file)) { return false; }
        if (!(lhs.messages == rhs.messages)) { return false; }
        if (!(lhs.bytes == rhs.bytes)) { return false; }
        if (!(lhs.drops == rhs.drops)) { return false; }
        if (!(lhs.error == rhs.error)) { return false; }
        if (!(lhs.gaps == rhs.gaps)) { return false; }
        if (!(lhs.lost == rhs.lost)) { return false; }
        return true;
    }

    inline std::vector<uint8_t> LoggerStatus::bincodeSerialize() const {
        auto serializer = serde::BincodeSerializer();
        serde::Serializable<LoggerStatus>::serialize(*this, serializer);
        return std::move(serializer).bytes();
    }

    inline LoggerStatus LoggerStatus::bincodeDeserialize(std::vector<uint8_t> input) {
        auto deserializer = serde::BincodeDeserializer(input);
        auto value = serde::Deserializable<LoggerStatus>::deserialize(deserializer);
        if (deserializer.get_buffer_offset() < input.size()) {
            throw serde::deserialization_error("Some input bytes were not read");
        }
        return value;
    }

} // end of namespace oberon_messages

template <>
template <typename Serializer>
void serde::Serializable<oberon_messages::LoggerStatus>::serialize(const oberon_messages::LoggerStatus &obj, Serializer &serializer) {
    serializer.increase_container_depth();
    serde::Serializable<decltype(obj.file)>::serialize(obj.file, serializer);
    serde::Serializable<decltype(obj.messages)>::serialize(obj.messages, serializer);
    serde::Serializable<decltype(obj.bytes)>::serialize(obj.bytes, serializer);
    serde::Serializable<decltype(obj.drops)>::serialize(obj.drops, serializer);
    serde::Serializable<decltype(obj.error)>::serialize(obj.error, serializer);
    serde::Serializable<decltype(obj.gaps)>::serialize(obj.gaps, serializer);
    serde::Serializable<decltype(obj.lost)>::serialize(obj.lost, serializer);
    serializer.decrease_container_depth();
}

template <>
template <typename Deserializer>
oberon_messages::LoggerStatus serde::Deserializable<oberon_messages::LoggerStatus>::deserialize(Deserializer &deserializer) {
    deserializer.increase_container_depth();
    oberon_messages::LoggerStatus obj;
    obj.file = serde::Deserializable<decltype(obj.file)>::deserialize(deserializer);
    obj.messages = serde::Deserializable<decltype(obj.messages)>::deserialize(deserializer);
    obj.bytes = serde::Deserializable<decltype(obj.bytes)>::deserialize(deserializer);
    obj.drops = serde::Deserializable<decltype(obj.drops)>::deserialize(deserializer);
    obj.error = serde::Deserializable<decltype(obj.error)>::deserialize(deserializer);
    obj.gaps = serde::Deserializable<decltype(obj.gaps)>::deserialize(deserializer);
    obj.lost = serde::Deserializable<decltype(obj.lost)>::deserialize(deserializer);
    deserializer.decrease_container_depth();
    return obj;
}

namespace oberon_messages {

    inline bool operator==(const LoggerStatusV1 &lhs, const LoggerStatusV1 &rhs) {
        if (!(lhs.file == rhs.file)) { return false; }
        if (!(lhs.messages == rhs.messages)) { return false; }
        if (!(lhs.bytes == rhs.bytes)) { return false; }
        if (!(lhs.drops == rhs.drops)) { return false; }
        if (!(lhs.error == rhs.error)) { return false; }
        return true;
    }

    inline std::vector<uint8_t> LoggerStatusV1::bincodeSerialize() const {
        auto serializer = serde::BincodeSerializer();
        serde::Serializable<LoggerStatusV1>::serialize(*this, serializer);
        return std::move(serializer).bytes();
    }

    inline LoggerStatusV1 LoggerStatusV1::bincodeDeserialize(std::vector<uint8_t> input) {
        auto deserializer = serde::BincodeDeserializer(input);
        auto value = serde::Deserializable<LoggerStatusV1>::deserialize(deserializer);
        if (deserializer.get_buffer_offset() < input.size()) {
            throw serde::deserialization_error("Some input bytes were not read");
        }
        return value;
    }

} // end of namespace oberon_messages

template <>
template <typename Serializer>
void serde::Serializable<oberon_messages::LoggerStatusV1>::serialize(const oberon_messages::LoggerStatusV1 &obj, Serializer &serializer) {
    serializer.increase_container_depth();
    serde::Serializable<decltype(obj.file)>::serialize(obj.file, serializer);
    serde::Serializable<decltype(obj.messages)>::serialize(obj.messages, serializer);
    serde::Serializable<decltype(obj.bytes)>::serialize(obj.bytes, serializer);
    serde::Serializable<decltype(obj.drops)>::serialize(obj.drops, serializer);
    serde::Serializable<decltype(obj.error)>::serialize(obj.error, serializer);
    serializer.decrease_container_depth();
}

template <>
template <typename Deserializer>
oberon_messages::LoggerStatusV1 serde::Deserializable<oberon_messages::LoggerStatusV1>::deserialize(Deserializer &deserializer) {
    deserializer.increase_container_depth();
    oberon_messages::LoggerStatusV1 obj;
    obj.file = serde::Deserializable<decltype(obj.file)>::deserialize(deserializer);
    obj.messages = serde::Deserializable<decltype(obj.messages)>::deserialize(deserializer);
    obj.bytes = serde::Deserializable<decltype(obj.bytes)>::deserialize(deserializer);
    obj.drops = serde::Deserializable<decltype(obj.drops)>::deserialize(deserializer);
    obj.error = serde::Deserializable<decltype(obj.error)>::deserialize(deserializer);
    deserializer.decrease_container_depth();
    return obj;
}

namespace oberon_messages {

    inline bool operator==(const MapAbsolute &lhs, const MapAbsolute &rhs) {
        if (!(lhs.filter == rhs.filter)) { return false; }
        if (!(lhs.landmarks == rhs.landmarks)) { return false; }
        return true;
    }

    inline std::vector<uint8_t> MapAbsolute::bincodeSerialize() const {
        auto serializer = serde::BincodeSerializer();
        serde::Serializable<MapAbsolute>::serialize(*this, serializer);
        return std::move(serializer).bytes();
    }

    inline MapAbsolute MapAbsolute::bincodeDeserialize(std::vector<uint8_t> input) {
        auto deserializer = serde::BincodeDeserializer(input);
        auto value = serde::Deserializable<MapAbsolute>::deserialize(deserializer);
        if (deserializer.get_buffer_offset() < input.size()) {
            throw serde::deserialization_error("Some input bytes were not read");
        }
        return value;
    }

} // end of namespace oberon_messages

template <>
template <typename Serializer>
void serde::Serializable<oberon_messages::MapAbsolute>::serialize(const oberon_messages::MapAbsolute &obj, Serializer &serializer) {
    serializer.increase_container_depth();
    serde::Serializable<decltype(obj.filter)>::serialize(obj.filter, serializer);
    serde::Serializable<decltype(obj.landmarks)>::serialize(obj.landmarks, serializer);
    serializer.decrease_container_depth();
}

template <>
template <typename Deserializer>
oberon_messages::MapAbsolute serde::Deserializable<oberon_messages::MapAbsolute>::deserialize(Deserializer &deserializer) {
    deserializer.increase_container_depth();
    oberon_messages::MapAbsolute obj;
    obj.filter = serde::Deserializable<decltype(obj.filter)>::deserialize(deserializer);
    obj.landmarks = serde::Deserializable<decltype(obj.landmarks)>::deserialize(deserializer);
    deserializer.decrease_container_depth();
    return obj;
}

namespace oberon_messages {

    inline bool operator==(const MapFilter &lhs, const MapFilter &rhs) {
        if (!(lhs.value == rhs.value)) { return false; }
        return true;
    }

    inline std::vector<uint8_t> MapFilter::bincodeSerialize() const {
        auto serializer = serde::BincodeSerializer();
        serde::Serializable<MapFilter>::serialize(*this, serializer);
        return std::move(serializer).bytes();
    }

    inline MapFilter MapFilter::bincodeDeserialize(std::vector<uint8_t> input) {
        auto deserializer = serde::BincodeDeserializer(input);
        auto value = serde::Deserializable<MapFilter>::deserialize(deserializer);
        if (deserializer.get_buffer_offset() < input.size()) {
            throw serde::deserialization_error("Some input bytes were not read");
        }
        return value;
    }

} // end of namespace oberon_messages

template <>
template <typename Serializer>
void serde::Serializable<oberon_messages::MapFilter>::serialize(const oberon_messages::MapFilter &obj, Serializer &serializer) {
    serializer.increase_container_depth();
    serde::Serializable<decltype(obj.value)>::serialize(obj.value, serializer);
    serializer.decrease_container_depth();
}

template <>
template <typename Deserializer>
oberon_messages::MapFilter serde::Deserializable<oberon_messages::MapFilter>::deserialize(Deserializer &deserializer) {
    deserializer.increase_container_depth();
    oberon_messages::MapFilter obj;
    obj.value = serde::Deserializable<decltype(obj.value)>::deserialize(deserializer);
    deserializer.decrease_container_depth();
    return obj;
}

namespace oberon_messages {

    inline bool operator==(const MapFilter::gpf &lhs, const MapFilter::gpf &rhs) {
        return true;
    }

    inline std::vector<uint8_t> MapFilter::gpf::bincodeSerialize() const {
        auto serializer = serde::BincodeSerializer();
        serde::Serializable<MapFilter::gpf>::serialize(*this, serializer);
        return std::move(serializer).bytes();
    }

    inline MapFilter::gpf MapFilter::gpf::bincodeDeserialize(std::vector<uint8_t> input) {
        auto deserializer = serde::BincodeDeserializer(input);
        auto value = serde::Deserializable<MapFilter::gpf>::deserialize(deserializer);
        if (deserializer.get_buffer_offset() < input.size()) {
            throw serde::deserialization_error("Some input bytes were not read");
        }
        return value;
    }

} // end of namespace oberon_messages

template <>
template <typename Serializer>
void serde::Serializable<oberon_messages::MapFilter::gpf>::serialize(const oberon_messages::MapFilter::gpf &obj, Serializer &serializer) {
}

template <>
template <typename Deserializer>
oberon_messages::MapFilter::gpf serde::Deserializable<oberon_messages::MapFilter::gpf>::deserialize(Deserializer &deserializer) {
    oberon_messages::MapFilter::gpf obj;
    return obj;
}

namespace oberon_messages {

    inline bool operator==(const MapFilter::amf &lhs, const MapFilter::amf &rhs) {
        return true;
    }

    inline std::vector<uint8_t> MapFilter::amf::bincodeSerialize() const {
        auto serializer = serde::BincodeSerializer();
        serde::Serializable<MapFilter::amf>::serialize(*this, serializer);
        return std::move(serializer).bytes();
    }

    inline MapFilter::amf MapFilter::amf::bincodeDeserialize(std::vector<uint8_t> input) {
        auto deserializer = serde::BincodeDeserializer(input);
        auto value = serde::Deserializable<MapFilter::amf>::deserialize(deserializer);
        if (deserializer.get_buffer_offset() < input.size()) {
            throw serde::deserialization_error("Some input bytes were not read");
        }
        return value;
    }

} // end of namespace oberon_messages

template <>
template <typename Serializer>
void serde::Serializable<oberon_messages::MapFilter::amf>::serialize(const oberon_messages::MapFilter::amf &obj, Serializer &serializer) {
}

template <>
template <typename Deserializer>
oberon_messages::MapFilter::amf serde::Deserializable<oberon_messages::MapFilter::amf>::deserialize(Deserializer &deserializer) {
    oberon_messages::MapFilter::amf obj;
    return obj;
}

namespace oberon_messages {

    inline bool operator==(const MapRelative &lhs, const MapRelative &rhs) {
        if (!(lhs.unconstrained == rhs.unconstrained)) { return false; }
        if (!(lhs.constrained == rhs.constrained)) { return false; }
        if (!(lhs.loops_used == rhs.loops_used)) { return false; }
        return true;
    }

    inline std::vector<uint8_t> MapRelative::bincodeSerialize() const {
        auto serializer = serde::BincodeSerializer();
        serde::Serializable<MapRelative>::serialize(*this, serializer);
        return std::move(serializer).bytes();
    }

    inline MapRelative MapRelative::bincodeDeserialize(std::vector<uint8_t> input) {
        auto deserializer = serde::BincodeDeserializer(input);
        auto value = serde::Deserializable<MapRelative>::deserialize(deserializer);
        if (deserializer.get_buffer_offset() < input.size()) {
            throw serde::deserialization_error("Some input bytes were not read");
        }
        return value;
    }

} // end of namespace oberon_messages

template <>
template <typename Serializer>
void serde::Serializable<oberon_messages::MapRelative>::serialize(const oberon_messages::MapRelative &obj, Serializer &serializer) {
    serializer.increase_container_depth();
    serde::Serializable<decltype(obj.unconstrained)>::serialize(obj.unconstrained, serializer);
    serde::Serializable<decltype(obj.constrained)>::serialize(obj.constrained, serializer);
    serde::Serializable<decltype(obj.loops_used)>::serialize(obj.loops_used, serializer);
    serializer.decrease_container_depth();
}

template <>
template <typename Deserializer>
oberon_messages::MapRelative serde::Deserializable<oberon_messages::MapRelative>::deserialize(Deserializer &deserializer) {
    deserializer.increase_container_depth();
    oberon_messages::MapRelative obj;
    obj.unconstrained = serde::Deserializable<decltype(obj.unconstrained)>::deserialize(deserializer);
    obj.constrained = serde::Deserializable<decltype(obj.constrained)>::deserialize(deserializer);
    obj.loops_used = serde::Deserializable<decltype(obj.loops_used)>::deserialize(deserializer);
    deserializer.decrease_container_depth();
    return obj;
}

namespace oberon_messages {

    inline bool operator==(const Odometry &lhs, const Odometry &rhs) {
        if (!(lhs.v == rhs.v)) { return false; }
        if (!(lhs.w == rhs.w)) { return false; }
        if (!(lhs.stamp == rhs.stamp)) { return false; }
        return true;
    }

    inline std::vector<uint8_t> Odometry::bincodeSerialize() const {
        auto serializer = serde::BincodeSerializer();
        serde::Serializable<Odometry>::serialize(*this, serializer);
        return std::move(serializer).bytes();
    }

    inline Odometry Odometry::bincodeDeserialize(std::vector<uint8_t> input) {
        auto deserializer = serde::BincodeDeserializer(input);
        auto value = serde::Deserializable<Odometry>::deserialize(deserializer);
        if (deserializer.get_buffer_offset() < input.size()) {
            throw serde::deserialization_error("Some input bytes were not read");
        }
        return value;
    }

} // end of namespace oberon_messages

template <>
template <typename Serializer>
void serde::Serializable<oberon_messages::Odometry>::serialize(const oberon_messages::Odometry &obj, Serializer &serializer) {
    serializer.increase_container_depth();
    serde::Serializable<decltype(obj.v)>::serialize(obj.v, serializer);
    serde::Serializable<decltype(obj.w)>::serialize(obj.w, serializer);
    serde::Serializable<decltype(obj.stamp)>::serialize(obj.stamp, serializer);
    serializer.decrease_container_depth();
}

template <>
template <typename Deserializer>
oberon_messages::Odometry serde::Deserializable<oberon_messages::Odometry>::deserialize(Deserializer &deserializer) {
    deserializer.increase_container_depth();
    oberon_messages::Odometry obj;
    obj.v = serde::Deserializable<decltype(obj.v)>::deserialize(deserializer);
    obj.w = serde::Deserializable<decltype(obj.w)>::deserialize(deserializer);
    obj.stamp = serde::Deserializable<decltype(obj.stamp)>::deserialize(deserializer);
    deserializer.decrease_container_depth();
    return obj;
}

namespace oberon_messages {

    inline bool operator==(const Overflow &lhs, const Overflow &rhs) {
        if (!(lhs.value == rhs.value)) { return false; }
        return true;
    }

    inline std::vector<uint8_t> Overflow::bincodeSerialize() const {
        auto serializer = serde::BincodeSerializer();
        serde::Serializable<Overflow>::serialize(*this, serializer);
        return std::move(serializer).bytes();
    }

    inline Overflow Overflow::bincodeDeserialize(std::vector<uint8_t> input) {
        auto deserializer = serde::BincodeDeserializer(input);
        auto value = serde::Deserializable<Overflow>::deserialize(deserializer);
        if (deserializer.get_buffer_offset() < input.size()) {
            throw serde::deserialization_error("Some input bytes were not read");
        }
        return value;
    }

} // end of namespace oberon_messages

template <>
template <typename Serializer>
void serde::Serializable<oberon_messages::Overflow>::serialize(const oberon_messages::Overflow &obj, Serializer &serializer) {
    serializer.increase_container_depth();
    serde::Serializable<decltype(obj.value)>::serialize(obj.value, serializer);
    serializer.decrease_container_depth();
}

template <>
template <typename Deserializer>
oberon_messages::Overflow serde::Deserializable<oberon_messages::Overflow>::deserialize(Deserializer &deserializer) {
    deserializer.increase_container_depth();
    oberon_messages::Overflow obj;
    obj.value = serde::Deserializable<decltype(obj.value)>::deserialize(deserializer);
    deserializer.decrease_container_depth();
    return obj;
}

namespace oberon_messages {

    inline bool operator==(const Overflow::DropOldest &lhs, const Overflow::DropOldest &rhs) {
        return true;
    }

    inline std::vector<uint8_t> Overflow::DropOldest::bincodeSerialize() const {
        auto serializer = serde::BincodeSerializer();
        serde::Serializable<Overflow::DropOldest>::serialize(*this, serializer);
        return std::move(serializer).bytes();
    }

    inline Overflow::DropOldest Overflow::DropOldest::bincodeDeserialize(std::vector<uint8_t> input) {
        auto deserializer = serde::BincodeDeserializer(input);
        auto value = serde::Deserializable<Overflow::DropOldest>::deserialize(deserializer);
        if (deserializer.get_buffer_offset() < input.size()) {
            throw serde::deserialization_error("Some input bytes were not read");
        }
        return value;
    }

} // end of namespace oberon_messages

template <>
template <typename Serializer>
void serde::Serializable<oberon_messages::Overflow::DropOldest>::serialize(const oberon_messages::Overflow::DropOldest &obj, Serializer &serializer) {
}

template <>
template <typename Deserializer>
oberon_messages::Overflow::DropOldest serde::Deserializable<oberon_messages::Overflow::DropOldest>::deserialize(Deserializer &deserializer) {
    oberon_messages::Overflow::DropOldest obj;
    return obj;
}

namespace oberon_messages {

    inline bool operator==(const Overflow::DropNewest &lhs, const Overflow::DropNewest &rhs) {
        return true;
    }

    inline std::vector<uint8_t> Overflow::DropNewest::bincodeSerialize() const {
        auto serializer = serde::BincodeSerializer();
        serde::Serializable<Overflow::DropNewest>::serialize(*this, serializer);
        return std::move(serializer).bytes();
    }

    inline Overflow::DropNewest Overflow::DropNewest::bincodeDeserialize(std::vector<uint8_t> input) {
        auto deserializer = serde::BincodeDeserializer(input);
        auto value = serde::Deserializable<Overflow::DropNewest>::deserialize(deserializer);
        if (deserializer.get_buffer_offset() < input.size()) {
            throw serde::deserialization_error("Some input bytes were not read");
        }
        return value;
    }

} // end of namespace oberon_messages

template <>
template <typename Serializer>
void serde::Serializable<oberon_messages::Overflow::DropNewest>::serialize(const oberon_messages::Overflow::DropNewest &obj, Serializer &serializer) {
}

template <>
template <typename Deserializer>
oberon_messages::Overflow::DropNewest serde::Deserializable<oberon_messages::Overflow::DropNewest>::deserialize(Deserializer &deserializer) {
    oberon_messages::Overflow::DropNewest obj;
    return obj;
}

namespace oberon_messages {

    inline bool operator==(const PidAxis &lhs, const PidAxis &rhs) {
        if (!(lhs.value == rhs.value)) { return false; }
        return true;
    }

    inline std::vector<uint8_t> PidAxis::bincodeSerialize() const {
        auto serializer = serde::BincodeSerializer();
        serde::Serializable<PidAxis>::serialize(*this, serializer);
        return std::move(serializer).bytes();
    }

    inline PidAxis PidAxis::bincodeDeserialize(std::vector<uint8_t> input) {
        auto deserializer = serde::BincodeDeserializer(input);
        auto value = serde::Deserializable<PidAxis>::deserialize(deserializer);
        if (deserializer.get_buffer_offset() < input.size()) {
            throw serde::deserialization_error("Some input bytes were not read");
        }
        return value;
    }

} // end of namespace oberon_messages

template <>
template <typename Serializer>
void serde::Serializable<oberon_messages::PidAxis>::serialize(const oberon_messages::PidAxis &obj, Serializer &serializer) {
    serializer.increase_container_depth();
    serde::Serializable<decltype(obj.value)>::serialize(obj.value, serializer);
    serializer.decrease_container_depth();
}

template <>
template <typename Deserializer>
oberon_messages::PidAxis serde::Deserializable<oberon_messages::PidAxis>::deserialize(Deserializer &deserializer) {
    deserializer.increase_container_depth();
    oberon_messages::PidAxis obj;
    obj.value = serde::Deserializable<decltype(obj.value)>::deserialize(deserializer);
    deserializer.decrease_container_depth();
    return obj;
}

namespace oberon_messages {

    inline bool operator==(const PidAxis::heading &lhs, const PidAxis::heading &rhs) {
        return true;
    }

    inline std::vector<uint8_t> PidAxis::heading::bincodeSerialize() const {
        auto serializer = serde::BincodeSerializer();
        serde::Serializable<PidAxis::heading>::serialize(*this, serializer);
        return std::move(serializer).bytes();
    }

    inline PidAxis::heading PidAxis::heading::bincodeDeserialize(std::vector<uint8_t> input) {
        auto deserializer = serde::BincodeDeserializer(input);
        auto value = serde::Deserializable<PidAxis::heading>::deserialize(deserializer);
        if (deserializer.get_buffer_offset() < input.size()) {
            throw serde::deserialization_error("Some input bytes were not read");
        }
        return value;
    }

} // end of namespace oberon_messages

template <>
template <typename Serializer>
void serde::Serializable<oberon_messages::PidAxis::heading>::serialize(const oberon_messages::PidAxis::heading &obj, Serializer &serializer) {
}

template <>
template <typename Deserializer>
oberon_messages::PidAxis::heading serde::Deserializable<oberon_messages::PidAxis::heading>::deserialize(Deserializer &deserializer) {
    oberon_messages::PidAxis::heading obj;
    return obj;
}

namespace oberon_messages {

    inline bool operator==(const PidAxis::depth &lhs, const PidAxis::depth &rhs) {
        return true;
    }

    inline std::vector<uint8_t> PidAxis::depth::bincodeSerialize() const {
        auto serializer = serde::BincodeSerializer();
        serde::Serializable<PidAxis::depth>::serialize(*this, serializer);
        return std::move(serializer).bytes();
    }

    inline PidAxis::depth PidAxis::depth::bincodeDeserialize(std::vector<uint8_t> input) {
        auto deserializer = serde::BincodeDeserializer(input);
        auto value = serde::Deserializable<PidAxis::depth>::deserialize(deserializer);
        if (deserializer.get_buffer_offset() < input.size()) {
            throw serde::deserialization_error("Some input bytes were not read");
        }
        return value;
    }

} // end of namespace oberon_messages

template <>
template <typename Serializer>
void serde::Serializable<oberon_messages::PidAxis::depth>::serialize(const oberon_messages::PidAxis::depth &obj, Serializer &serializer) {
}

template <>
template <typename Deserializer>
oberon_messages::PidAxis::depth serde::Deserializable<oberon_messages::PidAxis::depth>::deserialize(Deserializer &deserializer) {
    oberon_messages::PidAxis::depth obj;
    return obj;
}

namespace oberon_messages {

    inline bool operator==(const PidGains &lhs, const PidGains &rhs) {
        if (!(lhs.axis == rhs.axis)) { return false; }
        if (!(lhs.kp == rhs.kp)) { return false; }
        if (!(lhs.ki == rhs.ki)) { return false; }
        if (!(lhs.kd == rhs.kd)) { return false; }
        return true;
    }

    inline std::vector<uint8_t> PidGains::bincodeSerialize() const {
        auto serializer = serde::BincodeSerializer();
        serde::Serializable<PidGains>::serialize(*this, serializer);
        return std::move(serializer).bytes();
    }

    inline PidGains PidGains::bincodeDeserialize(std::vector<uint8_t> input) {
        auto deserializer = serde::BincodeDeserializer(input);
        auto value = serde::Deserializable<PidGains>::deserialize(deserializer);
        if (deserializer.get_buffer_offset() < input.size()) {
            throw serde::deserialization_error("Some input bytes were not read");
        }
        return value;
    }

} // end of namespace oberon_messages

template <>
template <typename Serializer>
void serde::Serializable<oberon_messages::PidGains>::serialize(const oberon_messages::PidGains &obj, Serializer &serializer) {
    serializer.increase_container_depth();
    serde::Serializable<decltype(obj.axis)>::serialize(obj.axis, serializer);
    serde::Serializable<decltype(obj.kp)>::serialize(obj.kp, serializer);
    serde::Serializable<decltype(obj.ki)>::serialize(obj.ki, serializer);
    serde::Serializable<decltype(obj.kd)>::serialize(obj.kd, serializer);
    serializer.decrease_container_depth();
}

template <>
template <typename Deserializer>
oberon_messages::PidGains serde::Deserializable<oberon_messages::PidGains>::deserialize(Deserializer &deserializer) {
    deserializer.increase_container_depth();
    oberon_messages::PidGains obj;
    obj.axis = serde::Deserializable<decltype(obj.axis)>::deserialize(deserializer);
    obj.kp = serde::Deserializable<decltype(obj.kp)>::deserialize(deserializer);
    obj.ki = serde::Deserializable<decltype(obj.ki)>::deserialize(deserializer);
    obj.kd = serde::Deserializable<decltype(obj.kd)>::deserialize(deserializer);
    deserializer.decrease_container_depth();
    return obj;
}

namespace oberon_messages {

    inline bool operator==(const PidMode &lhs, const PidMode &rhs) {
        if (!(lhs.value == rhs.value)) { return false; }
        return true;
    }

    inline std::vector<uint8_t> PidMode::bincodeSerialize() const {
        auto serializer = serde::BincodeSerializer();
        serde::Serializable<PidMode>::serialize(*this, serializer);
        return std::move(serializer).bytes();
    }

    inline PidMode PidMode::bincodeDeserialize(std::vector<uint8_t> input) {
        auto deserializer = serde::BincodeDeserializer(input);
        auto value = serde::Deserializable<PidMode>::deserialize(deserializer);
        if (deserializer.get_buffer_offset() < input.size()) {
            throw serde::deserialization_error("Some input bytes were not read");
        }
        return value;
    }

} // end of namespace oberon_messages

template <>
template <typename Serializer>
void serde::Serializable<oberon_messages::PidMode>::serialize(const oberon_messages::PidMode &obj, Serializer &serializer) {
    serializer.increase_container_depth();
    serde::Serializable<decltype(obj.value)>::serialize(obj.value, serializer);
    serializer.decrease_container_depth();
}

template <>
template <typename Deserializer>
oberon_messages::PidMode serde::Deserializable<oberon_messages::PidMode>::deserialize(Deserializer &deserializer) {
    deserializer.increase_container_depth();
    oberon_messages::PidMode obj;
    obj.value = serde::Deserializable<decltype(obj.value)>::deserialize(deserializer);
    deserializer.decrease_container_depth();
    return obj;
}

namespace oberon_messages {

    inline bool operator==(const PidMode::manual &lhs, const PidMode::manual &rhs) {
        return true;
    }

    inline std::vector<uint8_t> PidMode::manual::bincodeSerialize() const {
        auto serializer = serde::BincodeSerializer();
        serde::Serializable<PidMode::manual>::serialize(*this, serializer);
        return std::move(serializer).bytes();
    }

    inline PidMode::manual PidMode::manual::bincodeDeserialize(std::vector<uint8_t> input) {
        auto deserializer = serde::BincodeDeserializer(input);
        auto value = serde::Deserializable<PidMode::manual>::deserialize(deserializer);
        if (deserializer.get_buffer_offset() < input.size()) {
            throw serde::deserialization_error("Some input bytes were not read");
        }
        return value;
    }

} // end of namespace oberon_messages

template <>
template <typename Serializer>
void serde::Serializable<oberon_messages::PidMode::manual>::serialize(const oberon_messages::PidMode::manual &obj, Serializer &serializer) {
}

template <>
template <typename Deserializer>
oberon_messages::PidMode::manual serde::Deserializable<oberon_messages::PidMode::manual>::deserialize(Deserializer &deserializer) {
    oberon_messages::PidMode::manual obj;
    return obj;
}

namespace oberon_messages {

    inline bool operator==(const PidMode::helm &lhs, const PidMode::helm &rhs) {
        return true;
    }

    inline std::vector<uint8_t> PidMode::helm::bincodeSerialize() const {
        auto serializer = serde::BincodeSerializer();
        serde::Serializable<PidMode::helm>::serialize(*this, serializer);
        return std::move(serializer).bytes();
    }

    inline PidMode::helm PidMode::helm::bincodeDeserialize(std::vector<uint8_t> input) {
        auto deserializer = serde::BincodeDeserializer(input);
        auto value = serde::Deserializable<PidMode::helm>::deserialize(deserializer);
        if (deserializer.get_buffer_offset() < input.size()) {
            throw serde::deserialization_error("Some input bytes were not read");
        }
        return value;
    }

} // end of namespace oberon_messages

template <>
template <typename Serializer>
void serde::Serializable<oberon_messages::PidMode::helm>::serialize(const oberon_messages::PidMode::helm &obj, Serializer &serializer) {
}

template <>
template <typename Deserializer>
oberon_messages::PidMode::helm serde::Deserializable<oberon_messages::PidMode::helm>::deserialize(Deserializer &deserializer) {
    oberon_messages::PidMode::helm obj;
    return obj;
}

namespace oberon_messages {

    inline bool operator==(const PidMode::off &lhs, const PidMode::off &rhs) {
        return true;
    }

    inline std::vector<uint8_t> PidMode::off::bincodeSerialize() const {
        auto serializer = serde::BincodeSerializer();
        serde::Serializable<PidMode::off>::serialize(*this, serializer);
        return std::move(serializer).bytes();
    }

    inline PidMode::off PidMode::off::bincodeDeserialize(std::vector<uint8_t> input) {
        auto deserializer = serde::BincodeDeserializer(input);
        auto value = serde::Deserializable<PidMode::off>::deserialize(deserializer);
        if (deserializer.get_buffer_offset() < input.size()) {
            throw serde::deserialization_error("Some input bytes were not read");
        }
        return value;
    }

} // end of namespace oberon_messages

template <>
template <typename Serializer>
void serde::Serializable<oberon_messages::PidMode::off>::serialize(const oberon_messages::PidMode::off &obj, Serializer &serializer) {
}

template <>
template <typename Deserializer>
oberon_messages::PidMode::off serde::Deserializable<oberon_messages::PidMode::off>::deserialize(Deserializer &deserializer) {
    oberon_messages::PidMode::off obj;
    return obj;
}

namespace oberon_messages {

    inline bool operator==(const PidSetpoint &lhs, const PidSetpoint &rhs) {
        if (!(lhs.heading == rhs.heading)) { return false; }
        if (!(lhs.depth == rhs.depth)) { return false; }
        if (!(lhs.surge == rhs.surge)) { return false; }
        if (!(lhs.mode == rhs.mode)) { return false; }
        return true;
    }

    inline std::vector<uint8_t> PidSetpoint::bincodeSerialize() const {
        auto serializer = serde::BincodeSerializer();
        serde::Serializable<PidSetpoint>::serialize(*this, serializer);
        return std::move(serializer).bytes();
    }

    inline PidSetpoint PidSetpoint::bincodeDeserialize(std::vector<uint8_t> input) {
        auto deserializer = serde::BincodeDeserializer(input);
        auto value = serde::Deserializable<PidSetpoint>::deserialize(deserializer);
        if (deserializer.get_buffer_offset() < input.size()) {
            throw serde::deserialization_error("Some input bytes were not read");
        }
        return value;
    }

} // end of namespace oberon_messages

template <>
template <typename Serializer>
void serde::Serializable<oberon_messages::PidSetpoint>::serialize(const oberon_messages::PidSetpoint &obj, Serializer &serializer) {
    serializer.increase_container_depth();
    serde::Serializable<decltype(obj.heading)>::serialize(obj.heading, serializer);
    serde::Serializable<decltype(obj.depth)>::serialize(obj.depth, serializer);
    serde::Serializable<decltype(obj.surge)>::serialize(obj.surge, serializer);
    serde::Serializable<decltype(obj.mode)>::serialize(obj.mode, serializer);
    serializer.decrease_container_depth();
}

template <>
template <typename Deserializer>
oberon_messages::PidSetpoint serde::Deserializable<oberon_messages::PidSetpoint>::deserialize(Deserializer &deserializer) {
    deserializer.increase_container_depth();
    oberon_messages::PidSetpoint obj;
    obj.heading = serde::Deserializable<decltype(obj.heading)>::deserialize(deserializer);
    obj.depth = serde::Deserializable<decltype(obj.depth)>::deserialize(deserializer);
    obj.surge = serde::Deserializable<decltype(obj.surge)>::deserialize(deserializer);
    obj.mode = serde::Deserializable<decltype(obj.mode)>::deserialize(deserializer);
    deserializer.decrease_container_depth();
    return obj;
}

namespace oberon_messages {

    inline bool operator==(const PidStatus &lhs, const PidStatus &rhs) {
        if (!(lhs.mode == rhs.mode)) { return false; }
        if (!(lhs.heading_setpoint == rhs.heading_setpoint)) { return false; }
        if (!(lhs.depth_setpoint == rhs.depth_setpoint)) { return false; }
        if (!(lhs.surge_setpoint == rhs.surge_setpoint)) { return false; }
        if (!(lhs.heading_error == rhs.heading_error)) { return false; }
        if (!(lhs.depth_error == rhs.depth_error)) { return false; }
        if (!(lhs.output == rhs.output)) { return false; }
        if (!(lhs.waypoint == rhs.waypoint)) { return false; }
        if (!(lhs.stopped == rhs.stopped)) { return false; }
        return true;
    }

    inline std::vector<uint8_t> PidStatus::bincodeSerialize() const {
        auto serializer = serde::BincodeSerializer();
        serde::Serializable<PidStatus>::serialize(*this, serializer);
        return std::move(serializer).bytes();
    }

    inline PidStatus PidStatus::bincodeDeserialize(std::vector<uint8_t> input) {
        auto deserializer = serde::BincodeDeserializer(input);
        auto value = serde::Deserializable<PidStatus>::deserialize(deserializer);
        if (deserializer.get_buffer_offset() < input.size()) {
            throw serde::deserialization_error("Some input bytes were not read");
        }
        return value;
    }

} // end of namespace oberon_messages

template <>
template <typename Serializer>
void serde::Serializable<oberon_messages::PidStatus>::serialize(const oberon_messages::PidStatus &obj, Serializer &serializer) {
    serializer.increase_container_depth();
    serde::Serializable<decltype(obj.mode)>::serialize(obj.mode, serializer);
    serde::Serializable<decltype(obj.heading_setpoint)>::serialize(obj.heading_setpoint, serializer);
    serde::Serializable<decltype(obj.depth_setpoint)>::serialize(obj.depth_setpoint, serializer);
    serde::Serializable<decltype(obj.surge_setpoint)>::serialize(obj.surge_setpoint, serializer);
    serde::Serializable<decltype(obj.heading_error)>::serialize(obj.heading_error, serializer);
    serde::Serializable<decltype(obj.depth_error)>::serialize(obj.depth_error, serializer);
    serde::Serializable<decltype(obj.output)>::serialize(obj.output, serializer);
    serde::Serializable<decltype(obj.waypoint)>::serialize(obj.waypoint, serializer);
    serde::Serializable<decltype(obj.stopped)>::serialize(obj.stopped, serializer);
    serializer.decrease_container_depth();
}

template <>
template <typename Deserializer>
oberon_messages::PidStatus serde::Deserializable<oberon_messages::PidStatus>::deserialize(Deserializer &deserializer) {
    deserializer.increase_container_depth();
    oberon_messages::PidStatus obj;
    obj.mode = serde::Deserializable<decltype(obj.mode)>::deserialize(deserializer);
    obj.heading_setpoint = serde::Deserializable<decltype(obj.heading_setpoint)>::deserialize(deserializer);
    obj.depth_setpoint = serde::Deserializable<decltype(obj.depth_setpoint)>::deserialize(deserializer);
    obj.surge_setpoint = serde::Deserializable<decltype(obj.surge_setpoint)>::deserialize(deserializer);
    obj.heading_error = serde::Deserializable<decltype(obj.heading_error)>::deserialize(deserializer);
    obj.depth_error = serde::Deserializable<decltype(obj.depth_error)>::deserialize(deserializer);
    obj.output = serde::Deserializable<decltype(obj.output)>::deserialize(deserializer);
    obj.waypoint = serde::Deserializable<decltype(obj.waypoint)>::deserialize(deserializer);
    obj.stopped = serde::Deserializable<decltype(obj.stopped)>::deserialize(deserializer);
    deserializer.decrease_container_depth();
    return obj;
}

namespace oberon_messages {

    inline bool operator==(const PlaybackClock &lhs, const PlaybackClock &rhs) {
        if (!(lhs.log_time == rhs.log_time)) { return false; }
        if (!(lhs.rate == rhs.rate)) { return false; }
        if (!(lhs.paused == rhs.paused)) { return false; }
        return true;
    }

    inline std::vector<uint8_t> PlaybackClock::bincodeSerialize() const {
        auto serializer = serde::BincodeSerializer();
        serde::Serializable<PlaybackClock>::serialize(*this, serializer);
        return std::move(serializer).bytes();
    }

    inline PlaybackClock PlaybackClock::bincodeDeserialize(std::vector<uint8_t> input) {
        auto deserializer = serde::BincodeDeserializer(input);
        auto value = serde::Deserializable<PlaybackClock>::deserialize(deserializer);
        if (deserializer.get_buffer_offset() < input.size()) {
            throw serde::deserialization_error("Some input bytes were not read");
        }
        return value;
    }

} // end of namespace oberon_messages

template <>
template <typename Serializer>
void serde::Serializable<oberon_messages::PlaybackClock>::serialize(const oberon_messages::PlaybackClock &obj, Serializer &serializer) {
    serializer.increase_container_depth();
    serde::Serializable<decltype(obj.log_time)>::serialize(obj.log_time, serializer);
    serde::Serializable<decltype(obj.rate)>::serialize(obj.rate, serializer);
    serde::Serializable<decltype(obj.paused)>::serialize(obj.paused, serializer);
    serializer.decrease_container_depth();
}

template <>
template <typename Deserializer>
oberon_messages::PlaybackClock serde::Deserializable<oberon_messages::PlaybackClock>::deserialize(Deserializer &deserializer) {
    deserializer.increase_container_depth();
    oberon_messages::PlaybackClock obj;
    obj.log_time = serde::Deserializable<decltype(obj.log_time)>::deserialize(deserializer);
    obj.rate = serde::Deserializable<decltype(obj.rate)>::deserialize(deserializer);
    obj.paused = serde::Deserializable<decltype(obj.paused)>::deserialize(deserializer);
    deserializer.decrease_container_depth();
    return obj;
}

namespace oberon_messages {

    inline bool operator==(const PlaybackCommand &lhs, const PlaybackCommand &rhs) {
        if (!(lhs.value == rhs.value)) { return false; }
        return true;
    }

    inline std::vector<uint8_t> PlaybackCommand::bincodeSerialize() const {
        auto serializer = serde::BincodeSerializer();
        serde::Serializable<PlaybackCommand>::serialize(*this, serializer);
        return std::move(serializer).bytes();
    }

    inline PlaybackCommand PlaybackCommand::bincodeDeserialize(std::vector<uint8_t> input) {
        auto deserializer = serde::BincodeDeserializer(input);
        auto value = serde::Deserializable<PlaybackCommand>::deserialize(deserializer);
        if (deserializer.get_buffer_offset() < input.size()) {
            throw serde::deserialization_error("Some input bytes were not read");
        }
        return value;
    }

} // end of namespace oberon_messages

template <>
template <typename Serializer>
void serde::Serializable<oberon_messages::PlaybackCommand>::serialize(const oberon_messages::PlaybackCommand &obj, Serializer &serializer) {
    serializer.increase_container_depth();
    serde::Serializable<decltype(obj.value)>::serialize(obj.value, serializer);
    serializer.decrease_container_depth();
}

template <>
template <typename Deserializer>
oberon_messages::PlaybackCommand serde::Deserializable<oberon_messages::PlaybackCommand>::deserialize(Deserializer &deserializer) {
    deserializer.increase_container_depth();
    oberon_messages::PlaybackCommand obj;
    obj.value = serde::Deserializable<decltype(obj.value)>::deserialize(deserializer);
    deserializer.decrease_container_depth();
    return obj;
}

namespace oberon_messages {

    inline bool operator==(const PlaybackCommand::pause &lhs, const PlaybackCommand::pause &rhs) {
        return true;
    }

    inline std::vector<uint8_t> PlaybackCommand::pause::bincodeSerialize() const {
        auto serializer = serde::BincodeSerializer();
        serde::Serializable<PlaybackCommand::pause>::serialize(*this, serializer);
        return std::move(serializer).bytes();
    }

    inline PlaybackCommand::pause PlaybackCommand::pause::bincodeDeserialize(std::vector<uint8_t> input) {
        auto deserializer = serde::BincodeDeserializer(input);
        auto value = serde::Deserializable<PlaybackCommand::pause>::deserialize(deserializer);
        if (deserializer.get_buffer_offset() < input.size()) {
            throw serde::deserialization_error("Some input bytes were not read");
        }
        return value;
    }

} // end of namespace oberon_messages

template <>
template <typename Serializer>
void serde::Serializable<oberon_messages::PlaybackCommand::pause>::serialize(const oberon_messages::PlaybackCommand::pause &obj, Serializer &serializer) {
}

template <>
template <typename Deserializer>
oberon_messages::PlaybackCommand::pause serde::Deserializable<oberon_messages::PlaybackCommand::pause>::deserialize(Deserializer &deserializer) {
    oberon_messages::PlaybackCommand::pause obj;
    return obj;
}

namespace oberon_messages {

    inline bool operator==(const PlaybackCommand::resume &lhs, const PlaybackCommand::resume &rhs) {
        return true;
    }

    inline std::vector<uint8_t> PlaybackCommand::resume::bincodeSerialize() const {
        auto serializer = serde::BincodeSerializer();
        serde::Serializable<PlaybackCommand::resume>::serialize(*this, serializer);
        return std::move(serializer).bytes();
    }

    inline PlaybackCommand::resume PlaybackCommand::resume::bincodeDeserialize(std::vector<uint8_t> input) {
        auto deserializer = serde::BincodeDeserializer(input);
        auto value = serde::Deserializable<PlaybackCommand::resume>::deserialize(deserializer);
        if (deserializer.get_buffer_offset() < input.size()) {
            throw serde::deserialization_error("Some input bytes were not read");
        }
        return value;
    }

} // end of namespace oberon_messages

template <>
template <typename Serializer>
void serde::Serializable<oberon_messages::PlaybackCommand::resume>::serialize(const oberon_messages::PlaybackCommand::resume &obj, Serializer &serializer) {
}

template <>
template <typename Deserializer>
oberon_messages::PlaybackCommand::resume serde::Deserializable<oberon_messages::PlaybackCommand::resume>::deserialize(Deserializer &deserializer) {
    oberon_messages::PlaybackCommand::resume obj;
    return obj;
}

namespace oberon_messages {

    inline bool operator==(const PlaybackCommand::seek &lhs, const PlaybackCommand::seek &rhs) {
        return true;
    }

    inline std::vector<uint8_t> PlaybackCommand::seek::bincodeSerialize() const {
        auto serializer = serde::BincodeSerializer();
        serde::Serializable<PlaybackCommand::seek>::serialize(*this, serializer);
        return std::move(serializer).bytes();
    }

    inline PlaybackCommand::seek PlaybackCommand::seek::bincodeDeserialize(std::vector<uint8_t> input) {
        auto deserializer = serde::BincodeDeserializer(input);
        auto value = serde::Deserializable<PlaybackCommand::seek>::deserialize(deserializer);
        if (deserializer.get_buffer_offset() < input.size()) {
            throw serde::deserialization_error("Some input bytes were not read");
        }
        return value;
    }

} // end of namespace oberon_messages

template <>
template <typename Serializer>
void serde::Serializable<oberon_messages::PlaybackCommand::seek>::serialize(const oberon_messages::PlaybackCommand::seek &obj, Serializer &serializer) {
}

template <>
template <typename Deserializer>
oberon_messages::PlaybackCommand::seek serde::Deserializable<oberon_messages::PlaybackCommand::seek>::deserialize(Deserializer &deserializer) {
    oberon_messages::PlaybackCommand::seek obj;
    return obj;
}

namespace oberon_messages {

    inline bool operator==(const PlaybackCommand::seek_by &lhs, const PlaybackCommand::seek_by &rhs) {
        return true;
    }

    inline std::vector<uint8_t> PlaybackCommand::seek_by::bincodeSerialize() const {
        auto serializer = serde::BincodeSerializer();
        serde::Serializable<PlaybackCommand::seek_by>::serialize(*this, serializer);
        return std::move(serializer).bytes();
    }

    inline PlaybackCommand::seek_by PlaybackCommand::seek_by::bincodeDeserialize(std::vector<uint8_t> input) {
        auto deserializer = serde::BincodeDeserializer(input);
        auto value = serde::Deserializable<PlaybackCommand::seek_by>::deserialize(deserializer);
        if (deserializer.get_buffer_offset() < input.size()) {
            throw serde::deserialization_error("Some input bytes were not read");
        }
        return value;
    }

} // end of namespace oberon_messages

template <>
template <typename Serializer>
void serde::Serializable<oberon_messages::PlaybackCommand::seek_by>::serialize(const oberon_messages::PlaybackCommand::seek_by &obj, Serializer &serializer) {
}

template <>
template <typename Deserializer>
oberon_messages::PlaybackCommand::seek_by serde::Deserializable<oberon_messages::PlaybackCommand::seek_by>::deserialize(Deserializer &deserializer) {
    oberon_messages::PlaybackCommand::seek_by obj;
    return obj;
}

namespace oberon_messages {

    inline bool operator==(const PlaybackCommand::rate &lhs, const PlaybackCommand::rate &rhs) {
        return true;
    }

    inline std::vector<uint8_t> PlaybackCommand::rate::bincodeSerialize() const {
        auto serializer = serde::BincodeSerializer();
        serde::Serializable<PlaybackCommand::rate>::serialize(*this, serializer);
        return std::move(serializer).bytes();
    }

    inline PlaybackCommand::rate PlaybackCommand::rate::bincodeDeserialize(std::vector<uint8_t> input) {
        auto deserializer = serde::BincodeDeserializer(input);
        auto value = serde::Deserializable<PlaybackCommand::rate>::deserialize(deserializer);
        if (deserializer.get_buffer_offset() < input.size()) {
            throw serde::deserialization_error("Some input bytes were not read");
        }
        return value;
    }

} // end of namespace oberon_messages

template <>
template <typename Serializer>
void serde::Serializable<oberon_messages::PlaybackCommand::rate>::serialize(const oberon_messages::PlaybackCommand::rate &obj, Serializer &serializer) {
}

template <>
template <typename Deserializer>
oberon_messages::PlaybackCommand::rate serde::Deserializable<oberon_messages::PlaybackCommand::rate>::deserialize(Deserializer &deserializer) {
    oberon_messages::PlaybackCommand::rate obj;
    return obj;
}

namespace oberon_messages {

    inline bool operator==(const PlaybackCommand::step &lhs, const PlaybackCommand::step &rhs) {
        return true;
    }

    inline std::vector<uint8_t> PlaybackCommand::step::bincodeSerialize() const {
        auto serializer = serde::BincodeSerializer();
        serde::Serializable<PlaybackCommand::step>::serialize(*this, serializer);
        return std::move(serializer).bytes();
    }

    inline PlaybackCommand::step PlaybackCommand::step::bincodeDeserialize(std::vector<uint8_t> input) {
        auto deserializer = serde::BincodeDeserializer(input);
        auto value = serde::Deserializable<PlaybackCommand::step>::deserialize(deserializer);
        if (deserializer.get_buffer_offset() < input.size()) {
            throw serde::deserialization_error("Some input bytes were not read");
        }
        return value;
    }

} // end of namespace oberon_messages

template <>
template <typename Serializer>
void serde::Serializable<oberon_messages::PlaybackCommand::step>::serialize(const oberon_messages::PlaybackCommand::step &obj, Serializer &serializer) {
}

template <>
template <typename Deserializer>
oberon_messages::PlaybackCommand::step serde::Deserializable<oberon_messages::PlaybackCommand::step>::deserialize(Deserializer &deserializer) {
    oberon_messages::PlaybackCommand::step obj;
    return obj;
}

namespace oberon_messages {

    inline bool operator==(const PlaybackControl &lhs, const PlaybackControl &rhs) {
        if (!(lhs.target == rhs.target)) { return false; }
        if (!(lhs.command == rhs.command)) { return false; }
        if (!(lhs.value == rhs.value)) { return false; }
        return true;
    }

    inline std::vector<uint8_t> PlaybackControl::bincodeSerialize() const {
        auto serializer = serde::BincodeSerializer();
        serde::Serializable<PlaybackControl>::serialize(*this, serializer);
        return std::move(serializer).bytes();
    }

    inline PlaybackControl PlaybackControl::bincodeDeserialize(std::vector<uint8_t> input) {
        auto deserializer = serde::BincodeDeserializer(input);
        auto value = serde::Deserializable<PlaybackControl>::deserialize(deserializer);
        if (deserializer.get_buffer_offset() < input.size()) {
            throw serde::deserialization_error("Some input bytes were not read");
        }
        return value;
    }

} // end of namespace oberon_messages

template <>
template <typename Serializer>
void serde::Serializable<oberon_messages::PlaybackControl>::serialize(const oberon_messages::PlaybackControl &obj, Serializer &serializer) {
    serializer.increase_container_depth();
    serde::Serializable<decltype(obj.target)>::serialize(obj.target, serializer);
    serde::Serializable<decltype(obj.command)>::serialize(obj.command, serializer);
    serde::Serializable<decltype(obj.value)>::serialize(obj.value, serializer);
    serializer.decrease_container_depth();
}

template <>
template <typename Deserializer>
oberon_messages::PlaybackControl serde::Deserializable<oberon_messages::PlaybackControl>::deserialize(Deserializer &deserializer) {
    deserializer.increase_container_depth();
    oberon_messages::PlaybackControl obj;
    obj.target = serde::Deserializable<decltype(obj.target)>::deserialize(deserializer);
    obj.command = serde::Deserializable<decltype(obj.command)>::deserialize(deserializer);
    obj.value = serde::Deserializable<decltype(obj.value)>::deserialize(deserializer);
    deserializer.decrease_container_depth();
    return obj;
}

namespace oberon_messages {

    inline bool operator==(const PlaybackStatus &lhs, const PlaybackStatus &rhs) {
        if (!(lhs.file == rhs.file)) { return false; }
        if (!(lhs.position_s == rhs.position_s)) { return false; }
        if (!(lhs.duration_s == rhs.duration_s)) { return false; }
        if (!(lhs.rate == rhs.rate)) { return false; }
        if (!(lhs.paused == rhs.paused)) { return false; }
        if (!(lhs.sent == rhs.sent)) { return false; }
        return true;
    }

    inline std::vector<uint8_t> PlaybackStatus::bincodeSerialize() const {
        auto serializer = serde::BincodeSerializer();
        serde::Serializable<PlaybackStatus>::serialize(*this, serializer);
        return std::move(serializer).bytes();
    }

    inline PlaybackStatus PlaybackStatus::bincodeDeserialize(std::vector<uint8_t> input) {
        auto deserializer = serde::BincodeDeserializer(input);
        auto value = serde::Deserializable<PlaybackStatus>::deserialize(deserializer);
        if (deserializer.get_buffer_offset() < input.size()) {
            throw serde::deserialization_error("Some input bytes were not read");
        }
        return value;
    }

} // end of namespace oberon_messages

template <>
template <typename Serializer>
void serde::Serializable<oberon_messages::PlaybackStatus>::serialize(const oberon_messages::PlaybackStatus &obj, Serializer &serializer) {
    serializer.increase_container_depth();
    serde::Serializable<decltype(obj.file)>::serialize(obj.file, serializer);
    serde::Serializable<decltype(obj.position_s)>::serialize(obj.position_s, serializer);
    serde::Serializable<decltype(obj.duration_s)>::serialize(obj.duration_s, serializer);
    serde::Serializable<decltype(obj.rate)>::serialize(obj.rate, serializer);
    serde::Serializable<decltype(obj.paused)>::serialize(obj.paused, serializer);
    serde::Serializable<decltype(obj.sent)>::serialize(obj.sent, serializer);
    serializer.decrease_container_depth();
}

template <>
template <typename Deserializer>
oberon_messages::PlaybackStatus serde::Deserializable<oberon_messages::PlaybackStatus>::deserialize(Deserializer &deserializer) {
    deserializer.increase_container_depth();
    oberon_messages::PlaybackStatus obj;
    obj.file = serde::Deserializable<decltype(obj.file)>::deserialize(deserializer);
    obj.position_s = serde::Deserializable<decltype(obj.position_s)>::deserialize(deserializer);
    obj.duration_s = serde::Deserializable<decltype(obj.duration_s)>::deserialize(deserializer);
    obj.rate = serde::Deserializable<decltype(obj.rate)>::deserialize(deserializer);
    obj.paused = serde::Deserializable<decltype(obj.paused)>::deserialize(deserializer);
    obj.sent = serde::Deserializable<decltype(obj.sent)>::deserialize(deserializer);
    deserializer.decrease_container_depth();
    return obj;
}

namespace oberon_messages {

    inline bool operator==(const PrincipalReturn &lhs, const PrincipalReturn &rhs) {
        if (!(lhs.bearing == rhs.bearing)) { return false; }
        if (!(lhs.range == rhs.range)) { return false; }
        return true;
    }

    inline std::vector<uint8_t> PrincipalReturn::bincodeSerialize() const {
        auto serializer = serde::BincodeSerializer();
        serde::Serializable<PrincipalReturn>::serialize(*this, serializer);
        return std::move(serializer).bytes();
    }

    inline PrincipalReturn PrincipalReturn::bincodeDeserialize(std::vector<uint8_t> input) {
        auto deserializer = serde::BincodeDeserializer(input);
        auto value = serde::Deserializable<PrincipalReturn>::deserialize(deserializer);
        if (deserializer.get_buffer_offset() < input.size()) {
            throw serde::deserialization_error("Some input bytes were not read");
        }
        return value;
    }

} // end of namespace oberon_messages

template <>
template <typename Serializer>
void serde::Serializable<oberon_messages::PrincipalReturn>::serialize(const oberon_messages::PrincipalReturn &obj, Serializer &serializer) {
    serializer.increase_container_depth();
    serde::Serializable<decltype(obj.bearing)>::serialize(obj.bearing, serializer);
    serde::Serializable<decltype(obj.range)>::serialize(obj.range, serializer);
    serializer.decrease_container_depth();
}

template <>
template <typename Deserializer>
oberon_messages::PrincipalReturn serde::Deserializable<oberon_messages::PrincipalReturn>::deserialize(Deserializer &deserializer) {
    deserializer.increase_container_depth();
    oberon_messages::PrincipalReturn obj;
    obj.bearing = serde::Deserializable<decltype(obj.bearing)>::deserialize(deserializer);
    obj.range = serde::Deserializable<decltype(obj.range)>::deserialize(deserializer);
    deserializer.decrease_container_depth();
    return obj;
}

namespace oberon_messages {

    inline bool operator==(const ProcessStatus &lhs, const ProcessStatus &rhs) {
        if (!(lhs.name == rhs.name)) { return false; }
        if (!(lhs.address == rhs.address)) { return false; }
        if (!(lhs.version == rhs.version)) { return false; }
        if (!(lhs.since == rhs.since)) { return false; }
        if (!(lhs.replay == rhs.replay)) { return false; }
        if (!(lhs.msgs_in_per_s == rhs.msgs_in_per_s)) { return false; }
        if (!(lhs.msgs_out_per_s == rhs.msgs_out_per_s)) { return false; }
        if (!(lhs.bytes_in_per_s == rhs.bytes_in_per_s)) { return false; }
        if (!(lhs.bytes_out_per_s == rhs.bytes_out_per_s)) { return false; }
        if (!(lhs.msgs_in_per_s_10s == rhs.msgs_in_per_s_10s)) { return false; }
        if (!(lhs.msgs_out_per_s_10s == rhs.msgs_out_per_s_10s)) { return false; }
        if (!(lhs.bytes_in_per_s_10s == rhs.bytes_in_per_s_10s)) { return false; }
        if (!(lhs.bytes_out_per_s_10s == rhs.bytes_out_per_s_10s)) { return false; }
        if (!(lhs.msgs_in == rhs.msgs_in)) { return false; }
        if (!(lhs.msgs_out == rhs.msgs_out)) { return false; }
        if (!(lhs.drops == rhs.drops)) { return false; }
        if (!(lhs.queued_frames == rhs.queued_frames)) { return false; }
        if (!(lhs.subscriptions == rhs.subscriptions)) { return false; }
        return true;
    }

    inline std::vector<uint8_t> ProcessStatus::bincodeSerialize() const {
        auto serializer = serde::BincodeSerializer();
        serde::Serializable<ProcessStatus>::serialize(*this, serializer);
        return std::move(serializer).bytes();
    }

    inline ProcessStatus ProcessStatus::bincodeDeserialize(std::vector<uint8_t> input) {
        auto deserializer = serde::BincodeDeserializer(input);
        auto value = serde::Deserializable<ProcessStatus>::deserialize(deserializer);
        if (deserializer.get_buffer_offset() < input.size()) {
            throw serde::deserialization_error("Some input bytes were not read");
        }
        return value;
    }

} // end of namespace oberon_messages

template <>
template <typename Serializer>
void serde::Serializable<oberon_messages::ProcessStatus>::serialize(const oberon_messages::ProcessStatus &obj, Serializer &serializer) {
    serializer.increase_container_depth();
    serde::Serializable<decltype(obj.name)>::serialize(obj.name, serializer);
    serde::Serializable<decltype(obj.address)>::serialize(obj.address, serializer);
    serde::Serializable<decltype(obj.version)>::serialize(obj.version, serializer);
    serde::Serializable<decltype(obj.since)>::serialize(obj.since, serializer);
    serde::Serializable<decltype(obj.replay)>::serialize(obj.replay, serializer);
    serde::Serializable<decltype(obj.msgs_in_per_s)>::serialize(obj.msgs_in_per_s, serializer);
    serde::Serializable<decltype(obj.msgs_out_per_s)>::serialize(obj.msgs_out_per_s, serializer);
    serde::Serializable<decltype(obj.bytes_in_per_s)>::serialize(obj.bytes_in_per_s, serializer);
    serde::Serializable<decltype(obj.bytes_out_per_s)>::serialize(obj.bytes_out_per_s, serializer);
    serde::Serializable<decltype(obj.msgs_in_per_s_10s)>::serialize(obj.msgs_in_per_s_10s, serializer);
    serde::Serializable<decltype(obj.msgs_out_per_s_10s)>::serialize(obj.msgs_out_per_s_10s, serializer);
    serde::Serializable<decltype(obj.bytes_in_per_s_10s)>::serialize(obj.bytes_in_per_s_10s, serializer);
    serde::Serializable<decltype(obj.bytes_out_per_s_10s)>::serialize(obj.bytes_out_per_s_10s, serializer);
    serde::Serializable<decltype(obj.msgs_in)>::serialize(obj.msgs_in, serializer);
    serde::Serializable<decltype(obj.msgs_out)>::serialize(obj.msgs_out, serializer);
    serde::Serializable<decltype(obj.drops)>::serialize(obj.drops, serializer);
    serde::Serializable<decltype(obj.queued_frames)>::serialize(obj.queued_frames, serializer);
    serde::Serializable<decltype(obj.subscriptions)>::serialize(obj.subscriptions, serializer);
    serializer.decrease_container_depth();
}

template <>
template <typename Deserializer>
oberon_messages::ProcessStatus serde::Deserializable<oberon_messages::ProcessStatus>::deserialize(Deserializer &deserializer) {
    deserializer.increase_container_depth();
    oberon_messages::ProcessStatus obj;
    obj.name = serde::Deserializable<decltype(obj.name)>::deserialize(deserializer);
    obj.address = serde::Deserializable<decltype(obj.address)>::deserialize(deserializer);
    obj.version = serde::Deserializable<decltype(obj.version)>::deserialize(deserializer);
    obj.since = serde::Deserializable<decltype(obj.since)>::deserialize(deserializer);
    obj.replay = serde::Deserializable<decltype(obj.replay)>::deserialize(deserializer);
    obj.msgs_in_per_s = serde::Deserializable<decltype(obj.msgs_in_per_s)>::deserialize(deserializer);
    obj.msgs_out_per_s = serde::Deserializable<decltype(obj.msgs_out_per_s)>::deserialize(deserializer);
    obj.bytes_in_per_s = serde::Deserializable<decltype(obj.bytes_in_per_s)>::deserialize(deserializer);
    obj.bytes_out_per_s = serde::Deserializable<decltype(obj.bytes_out_per_s)>::deserialize(deserializer);
    obj.msgs_in_per_s_10s = serde::Deserializable<decltype(obj.msgs_in_per_s_10s)>::deserialize(deserializer);
    obj.msgs_out_per_s_10s = serde::Deserializable<decltype(obj.msgs_out_per_s_10s)>::deserialize(deserializer);
    obj.bytes_in_per_s_10s = serde::Deserializable<decltype(obj.bytes_in_per_s_10s)>::deserialize(deserializer);
    obj.bytes_out_per_s_10s = serde::Deserializable<decltype(obj.bytes_out_per_s_10s)>::deserialize(deserializer);
    obj.msgs_in = serde::Deserializable<decltype(obj.msgs_in)>::deserialize(deserializer);
    obj.msgs_out = serde::Deserializable<decltype(obj.msgs_out)>::deserialize(deserializer);
    obj.drops = serde::Deserializable<decltype(obj.drops)>::deserialize(deserializer);
    obj.queued_frames = serde::Deserializable<decltype(obj.queued_frames)>::deserialize(deserializer);
    obj.subscriptions = serde::Deserializable<decltype(obj.subscriptions)>::deserialize(deserializer);
    deserializer.decrease_container_depth();
    return obj;
}

namespace oberon_messages {

    inline bool operator==(const RefuseReason &lhs, const RefuseReason &rhs) {
        if (!(lhs.value == rhs.value)) { return false; }
        return true;
    }

    inline std::vector<uint8_t> RefuseReason::bincodeSerialize() const {
        auto serializer = serde::BincodeSerializer();
        serde::Serializable<RefuseReason>::serialize(*this, serializer);
        return std::move(serializer).bytes();
    }

    inline RefuseReason RefuseReason::bincodeDeserialize(std::vector<uint8_t> input) {
        auto deserializer = serde::BincodeDeserializer(input);
        auto value = serde::Deserializable<RefuseReason>::deserialize(deserializer);
        if (deserializer.get_buffer_offset() < input.size()) {
            throw serde::deserialization_error("Some input bytes were not read");
        }
        return value;
    }

} // end of namespace oberon_messages

template <>
template <typename Serializer>
void serde::Serializable<oberon_messages::RefuseReason>::serialize(const oberon_messages::RefuseReason &obj, Serializer &serializer) {
    serializer.increase_container_depth();
    serde::Serializable<decltype(obj.value)>::serialize(obj.value, serializer);
    serializer.decrease_container_depth();
}

template <>
template <typename Deserializer>
oberon_messages::RefuseReason serde::Deserializable<oberon_messages::RefuseReason>::deserialize(Deserializer &deserializer) {
    deserializer.increase_container_depth();
    oberon_messages::RefuseReason obj;
    obj.value = serde::Deserializable<decltype(obj.value)>::deserialize(deserializer);
    deserializer.decrease_container_depth();
    return obj;
}

namespace oberon_messages {

    inline bool operator==(const RefuseReason::NameInUse &lhs, const RefuseReason::NameInUse &rhs) {
        return true;
    }

    inline std::vector<uint8_t> RefuseReason::NameInUse::bincodeSerialize() const {
        auto serializer = serde::BincodeSerializer();
        serde::Serializable<RefuseReason::NameInUse>::serialize(*this, serializer);
        return std::move(serializer).bytes();
    }

    inline RefuseReason::NameInUse RefuseReason::NameInUse::bincodeDeserialize(std::vector<uint8_t> input) {
        auto deserializer = serde::BincodeDeserializer(input);
        auto value = serde::Deserializable<RefuseReason::NameInUse>::deserialize(deserializer);
        if (deserializer.get_buffer_offset() < input.size()) {
            throw serde::deserialization_error("Some input bytes were not read");
        }
        return value;
    }

} // end of namespace oberon_messages

template <>
template <typename Serializer>
void serde::Serializable<oberon_messages::RefuseReason::NameInUse>::serialize(const oberon_messages::RefuseReason::NameInUse &obj, Serializer &serializer) {
}

template <>
template <typename Deserializer>
oberon_messages::RefuseReason::NameInUse serde::Deserializable<oberon_messages::RefuseReason::NameInUse>::deserialize(Deserializer &deserializer) {
    oberon_messages::RefuseReason::NameInUse obj;
    return obj;
}

namespace oberon_messages {

    inline bool operator==(const RefuseReason::BadName &lhs, const RefuseReason::BadName &rhs) {
        return true;
    }

    inline std::vector<uint8_t> RefuseReason::BadName::bincodeSerialize() const {
        auto serializer = serde::BincodeSerializer();
        serde::Serializable<RefuseReason::BadName>::serialize(*this, serializer);
        return std::move(serializer).bytes();
    }

    inline RefuseReason::BadName RefuseReason::BadName::bincodeDeserialize(std::vector<uint8_t> input) {
        auto deserializer = serde::BincodeDeserializer(input);
        auto value = serde::Deserializable<RefuseReason::BadName>::deserialize(deserializer);
        if (deserializer.get_buffer_offset() < input.size()) {
            throw serde::deserialization_error("Some input bytes were not read");
        }
        return value;
    }

} // end of namespace oberon_messages

template <>
template <typename Serializer>
void serde::Serializable<oberon_messages::RefuseReason::BadName>::serialize(const oberon_messages::RefuseReason::BadName &obj, Serializer &serializer) {
}

template <>
template <typename Deserializer>
oberon_messages::RefuseReason::BadName serde::Deserializable<oberon_messages::RefuseReason::BadName>::deserialize(Deserializer &deserializer) {
    oberon_messages::RefuseReason::BadName obj;
    return obj;
}

namespace oberon_messages {

    inline bool operator==(const RefuseReason::ProtocolMismatch &lhs, const RefuseReason::ProtocolMismatch &rhs) {
        if (!(lhs.client == rhs.client)) { return false; }
        if (!(lhs.hub == rhs.hub)) { return false; }
        return true;
    }

    inline std::vector<uint8_t> RefuseReason::ProtocolMismatch::bincodeSerialize() const {
        auto serializer = serde::BincodeSerializer();
        serde::Serializable<RefuseReason::ProtocolMismatch>::serialize(*this, serializer);
        return std::move(serializer).bytes();
    }

    inline RefuseReason::ProtocolMismatch RefuseReason::ProtocolMismatch::bincodeDeserialize(std::vector<uint8_t> input) {
        auto deserializer = serde::BincodeDeserializer(input);
        auto value = serde::Deserializable<RefuseReason::ProtocolMismatch>::deserialize(deserializer);
        if (deserializer.get_buffer_offset() < input.size()) {
            throw serde::deserialization_error("Some input bytes were not read");
        }
        return value;
    }

} // end of namespace oberon_messages

template <>
template <typename Serializer>
void serde::Serializable<oberon_messages::RefuseReason::ProtocolMismatch>::serialize(const oberon_messages::RefuseReason::ProtocolMismatch &obj, Serializer &serializer) {
    serde::Serializable<decltype(obj.client)>::serialize(obj.client, serializer);
    serde::Serializable<decltype(obj.hub)>::serialize(obj.hub, serializer);
}

template <>
template <typename Deserializer>
oberon_messages::RefuseReason::ProtocolMismatch serde::Deserializable<oberon_messages::RefuseReason::ProtocolMismatch>::deserialize(Deserializer &deserializer) {
    oberon_messages::RefuseReason::ProtocolMismatch obj;
    obj.client = serde::Deserializable<decltype(obj.client)>::deserialize(deserializer);
    obj.hub = serde::Deserializable<decltype(obj.hub)>::deserialize(deserializer);
    return obj;
}

namespace oberon_messages {

    inline bool operator==(const RefuseReason::AuthFailed &lhs, const RefuseReason::AuthFailed &rhs) {
        return true;
    }

    inline std::vector<uint8_t> RefuseReason::AuthFailed::bincodeSerialize() const {
        auto serializer = serde::BincodeSerializer();
        serde::Serializable<RefuseReason::AuthFailed>::serialize(*this, serializer);
        return std::move(serializer).bytes();
    }

    inline RefuseReason::AuthFailed RefuseReason::AuthFailed::bincodeDeserialize(std::vector<uint8_t> input) {
        auto deserializer = serde::BincodeDeserializer(input);
        auto value = serde::Deserializable<RefuseReason::AuthFailed>::deserialize(deserializer);
        if (deserializer.get_buffer_offset() < input.size()) {
            throw serde::deserialization_error("Some input bytes were not read");
        }
        return value;
    }

} // end of namespace oberon_messages

template <>
template <typename Serializer>
void serde::Serializable<oberon_messages::RefuseReason::AuthFailed>::serialize(const oberon_messages::RefuseReason::AuthFailed &obj, Serializer &serializer) {
}

template <>
template <typename Deserializer>
oberon_messages::RefuseReason::AuthFailed serde::Deserializable<oberon_messages::RefuseReason::AuthFailed>::deserialize(Deserializer &deserializer) {
    oberon_messages::RefuseReason::AuthFailed obj;
    return obj;
}

namespace oberon_messages {

    inline bool operator==(const RefuseReason::BadHello &lhs, const RefuseReason::BadHello &rhs) {
        return true;
    }

    inline std::vector<uint8_t> RefuseReason::BadHello::bincodeSerialize() const {
        auto serializer = serde::BincodeSerializer();
        serde::Serializable<RefuseReason::BadHello>::serialize(*this, serializer);
        return std::move(serializer).bytes();
    }

    inline RefuseReason::BadHello RefuseReason::BadHello::bincodeDeserialize(std::vector<uint8_t> input) {
        auto deserializer = serde::BincodeDeserializer(input);
        auto value = serde::Deserializable<RefuseReason::BadHello>::deserialize(deserializer);
        if (deserializer.get_buffer_offset() < input.size()) {
            throw serde::deserialization_error("Some input bytes were not read");
        }
        return value;
    }

} // end of namespace oberon_messages

template <>
template <typename Serializer>
void serde::Serializable<oberon_messages::RefuseReason::BadHello>::serialize(const oberon_messages::RefuseReason::BadHello &obj, Serializer &serializer) {
}

template <>
template <typename Deserializer>
oberon_messages::RefuseReason::BadHello serde::Deserializable<oberon_messages::RefuseReason::BadHello>::deserialize(Deserializer &deserializer) {
    oberon_messages::RefuseReason::BadHello obj;
    return obj;
}

namespace oberon_messages {

    inline bool operator==(const RelativeState &lhs, const RelativeState &rhs) {
        if (!(lhs.i == rhs.i)) { return false; }
        if (!(lhs.j == rhs.j)) { return false; }
        if (!(lhs.estimate == rhs.estimate)) { return false; }
        if (!(lhs.cov == rhs.cov)) { return false; }
        return true;
    }

    inline std::vector<uint8_t> RelativeState::bincodeSerialize() const {
        auto serializer = serde::BincodeSerializer();
        serde::Serializable<RelativeState>::serialize(*this, serializer);
        return std::move(serializer).bytes();
    }

    inline RelativeState RelativeState::bincodeDeserialize(std::vector<uint8_t> input) {
        auto deserializer = serde::BincodeDeserializer(input);
        auto value = serde::Deserializable<RelativeState>::deserialize(deserializer);
        if (deserializer.get_buffer_offset() < input.size()) {
            throw serde::deserialization_error("Some input bytes were not read");
        }
        return value;
    }

} // end of namespace oberon_messages

template <>
template <typename Serializer>
void serde::Serializable<oberon_messages::RelativeState>::serialize(const oberon_messages::RelativeState &obj, Serializer &serializer) {
    serializer.increase_container_depth();
    serde::Serializable<decltype(obj.i)>::serialize(obj.i, serializer);
    serde::Serializable<decltype(obj.j)>::serialize(obj.j, serializer);
    serde::Serializable<decltype(obj.estimate)>::serialize(obj.estimate, serializer);
    serde::Serializable<decltype(obj.cov)>::serialize(obj.cov, serializer);
    serializer.decrease_container_depth();
}

template <>
template <typename Deserializer>
oberon_messages::RelativeState serde::Deserializable<oberon_messages::RelativeState>::deserialize(Deserializer &deserializer) {
    deserializer.increase_container_depth();
    oberon_messages::RelativeState obj;
    obj.i = serde::Deserializable<decltype(obj.i)>::deserialize(deserializer);
    obj.j = serde::Deserializable<decltype(obj.j)>::deserialize(deserializer);
    obj.estimate = serde::Deserializable<decltype(obj.estimate)>::deserialize(deserializer);
    obj.cov = serde::Deserializable<decltype(obj.cov)>::deserialize(deserializer);
    deserializer.decrease_container_depth();
    return obj;
}

namespace oberon_messages {

    inline bool operator==(const SimTruth &lhs, const SimTruth &rhs) {
        if (!(lhs.x == rhs.x)) { return false; }
        if (!(lhs.y == rhs.y)) { return false; }
        if (!(lhs.depth == rhs.depth)) { return false; }
        if (!(lhs.psi == rhs.psi)) { return false; }
        if (!(lhs.surge == rhs.surge)) { return false; }
        if (!(lhs.yaw_rate == rhs.yaw_rate)) { return false; }
        return true;
    }

    inline std::vector<uint8_t> SimTruth::bincodeSerialize() const {
        auto serializer = serde::BincodeSerializer();
        serde::Serializable<SimTruth>::serialize(*this, serializer);
        return std::move(serializer).bytes();
    }

    inline SimTruth SimTruth::bincodeDeserialize(std::vector<uint8_t> input) {
        auto deserializer = serde::BincodeDeserializer(input);
        auto value = serde::Deserializable<SimTruth>::deserialize(deserializer);
        if (deserializer.get_buffer_offset() < input.size()) {
            throw serde::deserialization_error("Some input bytes were not read");
        }
        return value;
    }

} // end of namespace oberon_messages

template <>
template <typename Serializer>
void serde::Serializable<oberon_messages::SimTruth>::serialize(const oberon_messages::SimTruth &obj, Serializer &serializer) {
    serializer.increase_container_depth();
    serde::Serializable<decltype(obj.x)>::serialize(obj.x, serializer);
    serde::Serializable<decltype(obj.y)>::serialize(obj.y, serializer);
    serde::Serializable<decltype(obj.depth)>::serialize(obj.depth, serializer);
    serde::Serializable<decltype(obj.psi)>::serialize(obj.psi, serializer);
    serde::Serializable<decltype(obj.surge)>::serialize(obj.surge, serializer);
    serde::Serializable<decltype(obj.yaw_rate)>::serialize(obj.yaw_rate, serializer);
    serializer.decrease_container_depth();
}

template <>
template <typename Deserializer>
oberon_messages::SimTruth serde::Deserializable<oberon_messages::SimTruth>::deserialize(Deserializer &deserializer) {
    deserializer.increase_container_depth();
    oberon_messages::SimTruth obj;
    obj.x = serde::Deserializable<decltype(obj.x)>::deserialize(deserializer);
    obj.y = serde::Deserializable<decltype(obj.y)>::deserialize(deserializer);
    obj.depth = serde::Deserializable<decltype(obj.depth)>::deserialize(deserializer);
    obj.psi = serde::Deserializable<decltype(obj.psi)>::deserialize(deserializer);
    obj.surge = serde::Deserializable<decltype(obj.surge)>::deserialize(deserializer);
    obj.yaw_rate = serde::Deserializable<decltype(obj.yaw_rate)>::deserialize(deserializer);
    deserializer.decrease_container_depth();
    return obj;
}

namespace oberon_messages {

    inline bool operator==(const SimWorld &lhs, const SimWorld &rhs) {
        if (!(lhs.pool_length == rhs.pool_length)) { return false; }
        if (!(lhs.pool_width == rhs.pool_width)) { return false; }
        if (!(lhs.landmarks == rhs.landmarks)) { return false; }
        return true;
    }

    inline std::vector<uint8_t> SimWorld::bincodeSerialize() const {
        auto serializer = serde::BincodeSerializer();
        serde::Serializable<SimWorld>::serialize(*this, serializer);
        return std::move(serializer).bytes();
    }

    inline SimWorld SimWorld::bincodeDeserialize(std::vector<uint8_t> input) {
        auto deserializer = serde::BincodeDeserializer(input);
        auto value = serde::Deserializable<SimWorld>::deserialize(deserializer);
        if (deserializer.get_buffer_offset() < input.size()) {
            throw serde::deserialization_error("Some input bytes were not read");
        }
        return value;
    }

} // end of namespace oberon_messages

template <>
template <typename Serializer>
void serde::Serializable<oberon_messages::SimWorld>::serialize(const oberon_messages::SimWorld &obj, Serializer &serializer) {
    serializer.increase_container_depth();
    serde::Serializable<decltype(obj.pool_length)>::serialize(obj.pool_length, serializer);
    serde::Serializable<decltype(obj.pool_width)>::serialize(obj.pool_width, serializer);
    serde::Serializable<decltype(obj.landmarks)>::serialize(obj.landmarks, serializer);
    serializer.decrease_container_depth();
}

template <>
template <typename Deserializer>
oberon_messages::SimWorld serde::Deserializable<oberon_messages::SimWorld>::deserialize(Deserializer &deserializer) {
    deserializer.increase_container_depth();
    oberon_messages::SimWorld obj;
    obj.pool_length = serde::Deserializable<decltype(obj.pool_length)>::deserialize(deserializer);
    obj.pool_width = serde::Deserializable<decltype(obj.pool_width)>::deserialize(deserializer);
    obj.landmarks = serde::Deserializable<decltype(obj.landmarks)>::deserialize(deserializer);
    deserializer.decrease_container_depth();
    return obj;
}

namespace oberon_messages {

    inline bool operator==(const SonarPing &lhs, const SonarPing &rhs) {
        if (!(lhs.bearing == rhs.bearing)) { return false; }
        if (!(lhs.max_range == rhs.max_range)) { return false; }
        if (!(lhs.bins == rhs.bins)) { return false; }
        return true;
    }

    inline std::vector<uint8_t> SonarPing::bincodeSerialize() const {
        auto serializer = serde::BincodeSerializer();
        serde::Serializable<SonarPing>::serialize(*this, serializer);
        return std::move(serializer).bytes();
    }

    inline SonarPing SonarPing::bincodeDeserialize(std::vector<uint8_t> input) {
        auto deserializer = serde::BincodeDeserializer(input);
        auto value = serde::Deserializable<SonarPing>::deserialize(deserializer);
        if (deserializer.get_buffer_offset() < input.size()) {
            throw serde::deserialization_error("Some input bytes were not read");
        }
        return value;
    }

} // end of namespace oberon_messages

template <>
template <typename Serializer>
void serde::Serializable<oberon_messages::SonarPing>::serialize(const oberon_messages::SonarPing &obj, Serializer &serializer) {
    serializer.increase_container_depth();
    serde::Serializable<decltype(obj.bearing)>::serialize(obj.bearing, serializer);
    serde::Serializable<decltype(obj.max_range)>::serialize(obj.max_range, serializer);
    serde::Serializable<decltype(obj.bins)>::serialize(obj.bins, serializer);
    serializer.decrease_container_depth();
}

template <>
template <typename Deserializer>
oberon_messages::SonarPing serde::Deserializable<oberon_messages::SonarPing>::deserialize(Deserializer &deserializer) {
    deserializer.increase_container_depth();
    oberon_messages::SonarPing obj;
    obj.bearing = serde::Deserializable<decltype(obj.bearing)>::deserialize(deserializer);
    obj.max_range = serde::Deserializable<decltype(obj.max_range)>::deserialize(deserializer);
    obj.bins = serde::Deserializable<decltype(obj.bins)>::deserialize(deserializer);
    deserializer.decrease_container_depth();
    return obj;
}

namespace oberon_messages {

    inline bool operator==(const SubscriptionInfo &lhs, const SubscriptionInfo &rhs) {
        if (!(lhs.id == rhs.id)) { return false; }
        if (!(lhs.name == rhs.name)) { return false; }
        if (!(lhs.source == rhs.source)) { return false; }
        return true;
    }

    inline std::vector<uint8_t> SubscriptionInfo::bincodeSerialize() const {
        auto serializer = serde::BincodeSerializer();
        serde::Serializable<SubscriptionInfo>::serialize(*this, serializer);
        return std::move(serializer).bytes();
    }

    inline SubscriptionInfo SubscriptionInfo::bincodeDeserialize(std::vector<uint8_t> input) {
        auto deserializer = serde::BincodeDeserializer(input);
        auto value = serde::Deserializable<SubscriptionInfo>::deserialize(deserializer);
        if (deserializer.get_buffer_offset() < input.size()) {
            throw serde::deserialization_error("Some input bytes were not read");
        }
        return value;
    }

} // end of namespace oberon_messages

template <>
template <typename Serializer>
void serde::Serializable<oberon_messages::SubscriptionInfo>::serialize(const oberon_messages::SubscriptionInfo &obj, Serializer &serializer) {
    serializer.increase_container_depth();
    serde::Serializable<decltype(obj.id)>::serialize(obj.id, serializer);
    serde::Serializable<decltype(obj.name)>::serialize(obj.name, serializer);
    serde::Serializable<decltype(obj.source)>::serialize(obj.source, serializer);
    serializer.decrease_container_depth();
}

template <>
template <typename Deserializer>
oberon_messages::SubscriptionInfo serde::Deserializable<oberon_messages::SubscriptionInfo>::deserialize(Deserializer &deserializer) {
    deserializer.increase_container_depth();
    oberon_messages::SubscriptionInfo obj;
    obj.id = serde::Deserializable<decltype(obj.id)>::deserialize(deserializer);
    obj.name = serde::Deserializable<decltype(obj.name)>::deserialize(deserializer);
    obj.source = serde::Deserializable<decltype(obj.source)>::deserialize(deserializer);
    deserializer.decrease_container_depth();
    return obj;
}

namespace oberon_messages {

    inline bool operator==(const ThrusterCmd &lhs, const ThrusterCmd &rhs) {
        if (!(lhs.port == rhs.port)) { return false; }
        if (!(lhs.starboard == rhs.starboard)) { return false; }
        if (!(lhs.vertical == rhs.vertical)) { return false; }
        return true;
    }

    inline std::vector<uint8_t> ThrusterCmd::bincodeSerialize() const {
        auto serializer = serde::BincodeSerializer();
        serde::Serializable<ThrusterCmd>::serialize(*this, serializer);
        return std::move(serializer).bytes();
    }

    inline ThrusterCmd ThrusterCmd::bincodeDeserialize(std::vector<uint8_t> input) {
        auto deserializer = serde::BincodeDeserializer(input);
        auto value = serde::Deserializable<ThrusterCmd>::deserialize(deserializer);
        if (deserializer.get_buffer_offset() < input.size()) {
            throw serde::deserialization_error("Some input bytes were not read");
        }
        return value;
    }

} // end of namespace oberon_messages

template <>
template <typename Serializer>
void serde::Serializable<oberon_messages::ThrusterCmd>::serialize(const oberon_messages::ThrusterCmd &obj, Serializer &serializer) {
    serializer.increase_container_depth();
    serde::Serializable<decltype(obj.port)>::serialize(obj.port, serializer);
    serde::Serializable<decltype(obj.starboard)>::serialize(obj.starboard, serializer);
    serde::Serializable<decltype(obj.vertical)>::serialize(obj.vertical, serializer);
    serializer.decrease_container_depth();
}

template <>
template <typename Deserializer>
oberon_messages::ThrusterCmd serde::Deserializable<oberon_messages::ThrusterCmd>::deserialize(Deserializer &deserializer) {
    deserializer.increase_container_depth();
    oberon_messages::ThrusterCmd obj;
    obj.port = serde::Deserializable<decltype(obj.port)>::deserialize(deserializer);
    obj.starboard = serde::Deserializable<decltype(obj.starboard)>::deserialize(deserializer);
    obj.vertical = serde::Deserializable<decltype(obj.vertical)>::deserialize(deserializer);
    deserializer.decrease_container_depth();
    return obj;
}

namespace oberon_messages {

    inline bool operator==(const VehiclePose &lhs, const VehiclePose &rhs) {
        if (!(lhs.filter == rhs.filter)) { return false; }
        if (!(lhs.x == rhs.x)) { return false; }
        if (!(lhs.y == rhs.y)) { return false; }
        if (!(lhs.cov == rhs.cov)) { return false; }
        return true;
    }

    inline std::vector<uint8_t> VehiclePose::bincodeSerialize() const {
        auto serializer = serde::BincodeSerializer();
        serde::Serializable<VehiclePose>::serialize(*this, serializer);
        return std::move(serializer).bytes();
    }

    inline VehiclePose VehiclePose::bincodeDeserialize(std::vector<uint8_t> input) {
        auto deserializer = serde::BincodeDeserializer(input);
        auto value = serde::Deserializable<VehiclePose>::deserialize(deserializer);
        if (deserializer.get_buffer_offset() < input.size()) {
            throw serde::deserialization_error("Some input bytes were not read");
        }
        return value;
    }

} // end of namespace oberon_messages

template <>
template <typename Serializer>
void serde::Serializable<oberon_messages::VehiclePose>::serialize(const oberon_messages::VehiclePose &obj, Serializer &serializer) {
    serializer.increase_container_depth();
    serde::Serializable<decltype(obj.filter)>::serialize(obj.filter, serializer);
    serde::Serializable<decltype(obj.x)>::serialize(obj.x, serializer);
    serde::Serializable<decltype(obj.y)>::serialize(obj.y, serializer);
    serde::Serializable<decltype(obj.cov)>::serialize(obj.cov, serializer);
    serializer.decrease_container_depth();
}

template <>
template <typename Deserializer>
oberon_messages::VehiclePose serde::Deserializable<oberon_messages::VehiclePose>::deserialize(Deserializer &deserializer) {
    deserializer.increase_container_depth();
    oberon_messages::VehiclePose obj;
    obj.filter = serde::Deserializable<decltype(obj.filter)>::deserialize(deserializer);
    obj.x = serde::Deserializable<decltype(obj.x)>::deserialize(deserializer);
    obj.y = serde::Deserializable<decltype(obj.y)>::deserialize(deserializer);
    obj.cov = serde::Deserializable<decltype(obj.cov)>::deserialize(deserializer);
    deserializer.decrease_container_depth();
    return obj;
}

namespace oberon_messages {

    inline bool operator==(const VsiQuery &lhs, const VsiQuery &rhs) {
        if (!(lhs.variable == rhs.variable)) { return false; }
        return true;
    }

    inline std::vector<uint8_t> VsiQuery::bincodeSerialize() const {
        auto serializer = serde::BincodeSerializer();
        serde::Serializable<VsiQuery>::serialize(*this, serializer);
        return std::move(serializer).bytes();
    }

    inline VsiQuery VsiQuery::bincodeDeserialize(std::vector<uint8_t> input) {
        auto deserializer = serde::BincodeDeserializer(input);
        auto value = serde::Deserializable<VsiQuery>::deserialize(deserializer);
        if (deserializer.get_buffer_offset() < input.size()) {
            throw serde::deserialization_error("Some input bytes were not read");
        }
        return value;
    }

} // end of namespace oberon_messages

template <>
template <typename Serializer>
void serde::Serializable<oberon_messages::VsiQuery>::serialize(const oberon_messages::VsiQuery &obj, Serializer &serializer) {
    serializer.increase_container_depth();
    serde::Serializable<decltype(obj.variable)>::serialize(obj.variable, serializer);
    serializer.decrease_container_depth();
}

template <>
template <typename Deserializer>
oberon_messages::VsiQuery serde::Deserializable<oberon_messages::VsiQuery>::deserialize(Deserializer &deserializer) {
    deserializer.increase_container_depth();
    oberon_messages::VsiQuery obj;
    obj.variable = serde::Deserializable<decltype(obj.variable)>::deserialize(deserializer);
    deserializer.decrease_container_depth();
    return obj;
}

namespace oberon_messages {

    inline bool operator==(const VsiReply &lhs, const VsiReply &rhs) {
        if (!(lhs.variable == rhs.variable)) { return false; }
        if (!(lhs.found == rhs.found)) { return false; }
        if (!(lhs.value == rhs.value)) { return false; }
        if (!(lhs.sigma == rhs.sigma)) { return false; }
        if (!(lhs.stamp == rhs.stamp)) { return false; }
        if (!(lhs.age == rhs.age)) { return false; }
        if (!(lhs.source == rhs.source)) { return false; }
        if (!(lhs.schema == rhs.schema)) { return false; }
        if (!(lhs.payload == rhs.payload)) { return false; }
        return true;
    }

    inline std::vector<uint8_t> VsiReply::bincodeSerialize() const {
        auto serializer = serde::BincodeSerializer();
        serde::Serializable<VsiReply>::serialize(*this, serializer);
        return std::move(serializer).bytes();
    }

    inline VsiReply VsiReply::bincodeDeserialize(std::vector<uint8_t> input) {
        auto deserializer = serde::BincodeDeserializer(input);
        auto value = serde::Deserializable<VsiReply>::deserialize(deserializer);
        if (deserializer.get_buffer_offset() < input.size()) {
            throw serde::deserialization_error("Some input bytes were not read");
        }
        return value;
    }

} // end of namespace oberon_messages

template <>
template <typename Serializer>
void serde::Serializable<oberon_messages::VsiReply>::serialize(const oberon_messages::VsiReply &obj, Serializer &serializer) {
    serializer.increase_container_depth();
    serde::Serializable<decltype(obj.variable)>::serialize(obj.variable, serializer);
    serde::Serializable<decltype(obj.found)>::serialize(obj.found, serializer);
    serde::Serializable<decltype(obj.value)>::serialize(obj.value, serializer);
    serde::Serializable<decltype(obj.sigma)>::serialize(obj.sigma, serializer);
    serde::Serializable<decltype(obj.stamp)>::serialize(obj.stamp, serializer);
    serde::Serializable<decltype(obj.age)>::serialize(obj.age, serializer);
    serde::Serializable<decltype(obj.source)>::serialize(obj.source, serializer);
    serde::Serializable<decltype(obj.schema)>::serialize(obj.schema, serializer);
    serde::Serializable<decltype(obj.payload)>::serialize(obj.payload, serializer);
    serializer.decrease_container_depth();
}

template <>
template <typename Deserializer>
oberon_messages::VsiReply serde::Deserializable<oberon_messages::VsiReply>::deserialize(Deserializer &deserializer) {
    deserializer.increase_container_depth();
    oberon_messages::VsiReply obj;
    obj.variable = serde::Deserializable<decltype(obj.variable)>::deserialize(deserializer);
    obj.found = serde::Deserializable<decltype(obj.found)>::deserialize(deserializer);
    obj.value = serde::Deserializable<decltype(obj.value)>::deserialize(deserializer);
    obj.sigma = serde::Deserializable<decltype(obj.sigma)>::deserialize(deserializer);
    obj.stamp = serde::Deserializable<decltype(obj.stamp)>::deserialize(deserializer);
    obj.age = serde::Deserializable<decltype(obj.age)>::deserialize(deserializer);
    obj.source = serde::Deserializable<decltype(obj.source)>::deserialize(deserializer);
    obj.schema = serde::Deserializable<decltype(obj.schema)>::deserialize(deserializer);
    obj.payload = serde::Deserializable<decltype(obj.payload)>::deserialize(deserializer);
    deserializer.decrease_container_depth();
    return obj;
}

namespace oberon_messages {

    inline bool operator==(const WorldLandmark &lhs, const WorldLandmark &rhs) {
        if (!(lhs.id == rhs.id)) { return false; }
        if (!(lhs.x == rhs.x)) { return false; }
        if (!(lhs.y == rhs.y)) { return false; }
        return true;
    }

    inline std::vector<uint8_t> WorldLandmark::bincodeSerialize() const {
        auto serializer = serde::BincodeSerializer();
        serde::Serializable<WorldLandmark>::serialize(*this, serializer);
        return std::move(serializer).bytes();
    }

    inline WorldLandmark WorldLandmark::bincodeDeserialize(std::vector<uint8_t> input) {
        auto deserializer = serde::BincodeDeserializer(input);
        auto value = serde::Deserializable<WorldLandmark>::deserialize(deserializer);
        if (deserializer.get_buffer_offset() < input.size()) {
            throw serde::deserialization_error("Some input bytes were not read");
        }
        return value;
    }

} // end of namespace oberon_messages

template <>
template <typename Serializer>
void serde::Serializable<oberon_messages::WorldLandmark>::serialize(const oberon_messages::WorldLandmark &obj, Serializer &serializer) {
    serializer.increase_container_depth();
    serde::Serializable<decltype(obj.id)>::serialize(obj.id, serializer);
    serde::Serializable<decltype(obj.x)>::serialize(obj.x, serializer);
    serde::Serializable<decltype(obj.y)>::serialize(obj.y, serializer);
    serializer.decrease_container_depth();
}

template <>
template <typename Deserializer>
oberon_messages::WorldLandmark serde::Deserializable<oberon_messages::WorldLandmark>::deserialize(Deserializer &deserializer) {
    deserializer.increase_container_depth();
    oberon_messages::WorldLandmark obj;
    obj.id = serde::Deserializable<decltype(obj.id)>::deserialize(deserializer);
    obj.x = serde::Deserializable<decltype(obj.x)>::deserialize(deserializer);
    obj.y = serde::Deserializable<decltype(obj.y)>::deserialize(deserializer);
    deserializer.decrease_container_depth();
    return obj;
}

namespace oberon_messages {

    inline bool operator==(const YawRate &lhs, const YawRate &rhs) {
        if (!(lhs.rate == rhs.rate)) { return false; }
        return true;
    }

    inline std::vector<uint8_t> YawRate::bincodeSerialize() const {
        auto serializer = serde::BincodeSerializer();
        serde::Serializable<YawRate>::serialize(*this, serializer);
        return std::move(serializer).bytes();
    }

    inline YawRate YawRate::bincodeDeserialize(std::vector<uint8_t> input) {
        auto deserializer = serde::BincodeDeserializer(input);
        auto value = serde::Deserializable<YawRate>::deserialize(deserializer);
        if (deserializer.get_buffer_offset() < input.size()) {
            throw serde::deserialization_error("Some input bytes were not read");
        }
        return value;
    }

} // end of namespace oberon_messages

template <>
template <typename Serializer>
void serde::Serializable<oberon_messages::YawRate>::serialize(const oberon_messages::YawRate &obj, Serializer &serializer) {
    serializer.increase_container_depth();
    serde::Serializable<decltype(obj.rate)>::serialize(obj.rate, serializer);
    serializer.decrease_container_depth();
}

template <>
template <typename Deserializer>
oberon_messages::YawRate serde::Deserializable<oberon_messages::YawRate>::deserialize(Deserializer &deserializer) {
    deserializer.increase_container_depth();
    oberon_messages::YawRate obj;
    obj.rate = serde::Deserializable<decltype(obj.rate)>::deserialize(deserializer);
    deserializer.decrease_container_depth();
    return obj;
}

// ---- the catalogue ----
namespace oberon_catalogue {

template <typename T> struct Schema;  // Schema<T>::id: the schema id of payload type T

constexpr uint16_t PROTOCOL_VERSION = 2;

template <> struct Schema<double> { static constexpr uint32_t id = 0xb65b89ad; static constexpr const char *name = "f64"; static constexpr uint32_t version = 1; };
template <> struct Schema<std::string> { static constexpr uint32_t id = 0x77241758; static constexpr const char *name = "string"; static constexpr uint32_t version = 1; };
template <> struct Schema<std::vector<uint8_t>> { static constexpr uint32_t id = 0x037edc9c; static constexpr const char *name = "bytes"; static constexpr uint32_t version = 1; };
template <> struct Schema<oberon_messages::SimTruth> { static constexpr uint32_t id = 0x5fc329d3; static constexpr const char *name = "SimTruth"; static constexpr uint32_t version = 1; };
template <> struct Schema<oberon_messages::SimWorld> { static constexpr uint32_t id = 0x0a0a1470; static constexpr const char *name = "SimWorld"; static constexpr uint32_t version = 1; };
template <> struct Schema<oberon_messages::YawRate> { static constexpr uint32_t id = 0xa868964e; static constexpr const char *name = "YawRate"; static constexpr uint32_t version = 1; };
template <> struct Schema<oberon_messages::Heading> { static constexpr uint32_t id = 0x691ce9fb; static constexpr const char *name = "Heading"; static constexpr uint32_t version = 1; };
template <> struct Schema<oberon_messages::Odometry> { static constexpr uint32_t id = 0x61d12b52; static constexpr const char *name = "Odometry"; static constexpr uint32_t version = 1; };
template <> struct Schema<oberon_messages::Depth> { static constexpr uint32_t id = 0x13b6e7ae; static constexpr const char *name = "Depth"; static constexpr uint32_t version = 1; };
template <> struct Schema<oberon_messages::SonarPing> { static constexpr uint32_t id = 0x2ea8fde4; static constexpr const char *name = "SonarPing"; static constexpr uint32_t version = 1; };
template <> struct Schema<oberon_messages::PrincipalReturn> { static constexpr uint32_t id = 0xb10a98f5; static constexpr const char *name = "PrincipalReturn"; static constexpr uint32_t version = 1; };
template <> struct Schema<oberon_messages::LandmarkObs> { static constexpr uint32_t id = 0x3bd4e3ce; static constexpr const char *name = "LandmarkObs"; static constexpr uint32_t version = 2; };
template <> struct Schema<oberon_messages::LandmarkObsV1> { static constexpr uint32_t id = 0x3ad4e23b; static constexpr const char *name = "LandmarkObs"; static constexpr uint32_t version = 1; };
template <> struct Schema<oberon_messages::VsiQuery> { static constexpr uint32_t id = 0x035ca1c5; static constexpr const char *name = "VsiQuery"; static constexpr uint32_t version = 1; };
template <> struct Schema<oberon_messages::VsiReply> { static constexpr uint32_t id = 0xc1ace4e1; static constexpr const char *name = "VsiReply"; static constexpr uint32_t version = 1; };
template <> struct Schema<oberon_messages::PidSetpoint> { static constexpr uint32_t id = 0x413f6e3c; static constexpr const char *name = "PidSetpoint"; static constexpr uint32_t version = 1; };
template <> struct Schema<oberon_messages::PidGains> { static constexpr uint32_t id = 0xe032cbc6; static constexpr const char *name = "PidGains"; static constexpr uint32_t version = 1; };
template <> struct Schema<oberon_messages::ThrusterCmd> { static constexpr uint32_t id = 0x11129b98; static constexpr const char *name = "ThrusterCmd"; static constexpr uint32_t version = 1; };
template <> struct Schema<oberon_messages::PidStatus> { static constexpr uint32_t id = 0xe14ca7e4; static constexpr const char *name = "PidStatus"; static constexpr uint32_t version = 1; };
template <> struct Schema<oberon_messages::MapRelative> { static constexpr uint32_t id = 0x69a619ef; static constexpr const char *name = "MapRelative"; static constexpr uint32_t version = 1; };
template <> struct Schema<oberon_messages::MapAbsolute> { static constexpr uint32_t id = 0x8b91d4c0; static constexpr const char *name = "MapAbsolute"; static constexpr uint32_t version = 1; };
template <> struct Schema<oberon_messages::VehiclePose> { static constexpr uint32_t id = 0xb7fad23a; static constexpr const char *name = "VehiclePose"; static constexpr uint32_t version = 1; };
template <> struct Schema<oberon_messages::HubProcessJoined> { static constexpr uint32_t id = 0x3b5fbd24; static constexpr const char *name = "HubProcessJoined"; static constexpr uint32_t version = 1; };
template <> struct Schema<oberon_messages::HubProcessLeft> { static constexpr uint32_t id = 0xa85fcf64; static constexpr const char *name = "HubProcessLeft"; static constexpr uint32_t version = 1; };
template <> struct Schema<oberon_messages::HubStatus> { static constexpr uint32_t id = 0xb29f60d2; static constexpr const char *name = "HubStatus"; static constexpr uint32_t version = 1; };
template <> struct Schema<oberon_messages::LoggerStatus> { static constexpr uint32_t id = 0xfc7ce780; static constexpr const char *name = "LoggerStatus"; static constexpr uint32_t version = 2; };
template <> struct Schema<oberon_messages::LoggerStatusV1> { static constexpr uint32_t id = 0xff7cec39; static constexpr const char *name = "LoggerStatus"; static constexpr uint32_t version = 1; };
template <> struct Schema<oberon_messages::PlaybackStatus> { static constexpr uint32_t id = 0x8d80d652; static constexpr const char *name = "PlaybackStatus"; static constexpr uint32_t version = 1; };
template <> struct Schema<oberon_messages::AppStatus> { static constexpr uint32_t id = 0x6814ac12; static constexpr const char *name = "AppStatus"; static constexpr uint32_t version = 1; };
template <> struct Schema<oberon_messages::Alarm> { static constexpr uint32_t id = 0xb56d02be; static constexpr const char *name = "Alarm"; static constexpr uint32_t version = 1; };
template <> struct Schema<oberon_messages::PlaybackControl> { static constexpr uint32_t id = 0x214ae62f; static constexpr const char *name = "PlaybackControl"; static constexpr uint32_t version = 1; };
template <> struct Schema<oberon_messages::PlaybackClock> { static constexpr uint32_t id = 0x866d2f8e; static constexpr const char *name = "PlaybackClock"; static constexpr uint32_t version = 1; };
template <> struct Schema<oberon_messages::KeyValues> { static constexpr uint32_t id = 0xf54ad626; static constexpr const char *name = "KeyValues"; static constexpr uint32_t version = 1; };

// Message names and the payload type each carries.
struct SIM_TRUTH { static constexpr const char *name = "SIM_TRUTH"; using type = oberon_messages::SimTruth; };
struct SIM_WORLD { static constexpr const char *name = "SIM_WORLD"; using type = oberon_messages::SimWorld; };
struct YAW_RATE { static constexpr const char *name = "YAW_RATE"; using type = oberon_messages::YawRate; };
struct HEADING { static constexpr const char *name = "HEADING"; using type = oberon_messages::Heading; };
struct ODOMETRY { static constexpr const char *name = "ODOMETRY"; using type = oberon_messages::Odometry; };
struct DEPTH { static constexpr const char *name = "DEPTH"; using type = oberon_messages::Depth; };
struct SONAR_PING { static constexpr const char *name = "SONAR_PING"; using type = oberon_messages::SonarPing; };
struct PRINCIPAL_RETURN { static constexpr const char *name = "PRINCIPAL_RETURN"; using type = oberon_messages::PrincipalReturn; };
struct LANDMARK_OBS { static constexpr const char *name = "LANDMARK_OBS"; using type = oberon_messages::LandmarkObs; };
struct VSI_QUERY { static constexpr const char *name = "VSI_QUERY"; using type = oberon_messages::VsiQuery; };
struct VSI_REPLY { static constexpr const char *name = "VSI_REPLY"; using type = oberon_messages::VsiReply; };
struct PID_SETPOINT { static constexpr const char *name = "PID_SETPOINT"; using type = oberon_messages::PidSetpoint; };
struct PID_GAINS { static constexpr const char *name = "PID_GAINS"; using type = oberon_messages::PidGains; };
struct THRUSTER_CMD { static constexpr const char *name = "THRUSTER_CMD"; using type = oberon_messages::ThrusterCmd; };
struct PID_STATUS { static constexpr const char *name = "PID_STATUS"; using type = oberon_messages::PidStatus; };
struct MAP_RELATIVE { static constexpr const char *name = "MAP_RELATIVE"; using type = oberon_messages::MapRelative; };
struct MAP_ABSOLUTE { static constexpr const char *name = "MAP_ABSOLUTE"; using type = oberon_messages::MapAbsolute; };
struct VEHICLE_POSE { static constexpr const char *name = "VEHICLE_POSE"; using type = oberon_messages::VehiclePose; };
struct HUB_PROCESS_JOINED { static constexpr const char *name = "HUB_PROCESS_JOINED"; using type = oberon_messages::HubProcessJoined; };
struct HUB_PROCESS_LEFT { static constexpr const char *name = "HUB_PROCESS_LEFT"; using type = oberon_messages::HubProcessLeft; };
struct HUB_STATUS { static constexpr const char *name = "HUB_STATUS"; using type = oberon_messages::HubStatus; };
struct LOGGER_STATUS { static constexpr const char *name = "LOGGER_STATUS"; using type = oberon_messages::LoggerStatus; };
struct PLAYBACK_STATUS { static constexpr const char *name = "PLAYBACK_STATUS"; using type = oberon_messages::PlaybackStatus; };
struct APP_STATUS { static constexpr const char *name = "APP_STATUS"; using type = oberon_messages::AppStatus; };
struct ALARM { static constexpr const char *name = "ALARM"; using type = oberon_messages::Alarm; };
struct PLAYBACK_CONTROL { static constexpr const char *name = "PLAYBACK_CONTROL"; using type = oberon_messages::PlaybackControl; };
struct PLAYBACK_CLOCK { static constexpr const char *name = "PLAYBACK_CLOCK"; using type = oberon_messages::PlaybackClock; };

} // end of namespace oberon_catalogue
