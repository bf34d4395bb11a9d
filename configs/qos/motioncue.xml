<?xml version="1.0" encoding="UTF-8" ?>
<!-- motioncue QoS profiles (Fast DDS 2.9). Loaded with load_XML_profiles_file() and used
     through create_*_with_profile(): Fast DDS 2.9 ignores XML on modified copies of the
     default QoS objects. -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <!-- Loopback only: nothing leaves the machine (tests, single-computer runs). -->
      <transport_descriptor>
        <transport_id>udp_loopback</transport_id>
        <type>UDPv4</type>
        <interfaceWhiteList><address>127.0.0.1</address></interfaceWhiteList>
        <maxInitialPeersRange>64</maxInitialPeersRange>
      </transport_descriptor>
      <transport_descriptor>
        <transport_id>shm</transport_id>
        <type>SHM</type>
      </transport_descriptor>
      <!-- Several computers: every interface. With peers given (option peers), each peer address is
           tried for participants 0..15: every process of one computer. -->
      <transport_descriptor>
        <transport_id>udp_lan</transport_id>
        <type>UDPv4</type>
        <maxInitialPeersRange>16</maxInitialPeersRange>
      </transport_descriptor>
    </transport_descriptors>

    <!-- Participants. A short lease so that a killed process is dropped within seconds. -->
    <participant profile_name="loopback_udp">
      <rtps>
        <builtin>
          <discovery_config>
            <leaseDuration><sec>2</sec></leaseDuration>
            <leaseAnnouncement><nanosec>500000000</nanosec></leaseAnnouncement>
          </discovery_config>
          <initialPeersList>
            <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
          </initialPeersList>
        </builtin>
        <userTransports><transport_id>udp_loopback</transport_id></userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
      </rtps>
    </participant>

    <participant profile_name="loopback_shm">
      <rtps>
        <builtin>
          <discovery_config>
            <leaseDuration><sec>2</sec></leaseDuration>
            <leaseAnnouncement><nanosec>500000000</nanosec></leaseAnnouncement>
          </discovery_config>
          <initialPeersList>
            <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
          </initialPeersList>
        </builtin>
        <!-- Discovery on loopback UDP; user data through shared memory. -->
        <userTransports>
          <transport_id>shm</transport_id>
          <transport_id>udp_loopback</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
      </rtps>
    </participant>

    <!-- Simulator computers on one network: multicast discovery on every interface. -->
    <!-- Several computers. UDP only, between the services of one computer too: each service runs
         as its own user (its security key its own), and Fast DDS 2.9.1 makes its shared-memory
         segments 0644 whatever the umask, so a service cannot write another user's port, and
         the two exchange nothing, silently (seen here: a console as another user saw no
         platform). UDP also never waits on a dead reader's lock (see the streams below). -->
    <participant profile_name="lan">
      <rtps>
        <builtin>
          <discovery_config>
            <leaseDuration><sec>5</sec></leaseDuration>
            <leaseAnnouncement><sec>1</sec></leaseAnnouncement>
          </discovery_config>
        </builtin>
        <userTransports>
          <transport_id>udp_lan</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
      </rtps>
    </participant>

    <!-- Streams at loop rate, reliable (streams: reliable): every sample arrives, for
         recordings that must be complete (analysis, the offline-equivalence test). A history of
         500 samples (1 s at 500 Hz) on both sides, so that a reader held off the processor for
         a while (a recorder on a busy computer) still loses nothing: 64 were seen to lose a
         sample under two parallel test suites. Transient local: a reader that matches late (a
         recorder whose discovery of a stage ended after the flight started) still gets the
         samples of the last second.
         No DDS deadline on any stream: Fast DDS 2.9 re-arms an event-thread timer on every write
         and every receipt under it, a thread wakeup per sample. Each reader keeps the streams'
         deadline itself (bus::StreamWatch, 20 ms: four 500 Hz periods), and the platform's own
         command watchdog settles the base when commands stop.
         No data sharing on any stream, writer or reader: a data-sharing write takes an
         interprocess lock of each reader on the computer, and waits a second (then throws)
         when that reader was killed holding it, so one dead recorder or console would stall
         every stage it reads. Over the network stack a dead reader costs nothing. Measured
         against data sharing with motioncue-bench, interleaved: p50 215 to 237 us against 212
         to 214, p99 622 to 795 us against 576 to 681, CPU within the noise. (The SHM transport,
         transport: shm, takes such locks too: the default UDP loopback is the safe one.) -->
    <data_writer profile_name="stream">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>500</depth></historyQos></topic>
      <!-- A datagram lost on the wire is repaired within a heartbeat (20 ms), long before the
           history overwrites it. The default heartbeat of 3 s loses it for good. -->
      <times>
        <heartbeatPeriod><sec>0</sec><nanosec>20000000</nanosec></heartbeatPeriod>
        <nackResponseDelay><sec>0</sec><nanosec>1000000</nanosec></nackResponseDelay>
      </times>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
    </data_writer>
    <data_reader profile_name="stream">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>500</depth></historyQos></topic>
      <times>
        <heartbeatResponseDelay><sec>0</sec><nanosec>1000000</nanosec></heartbeatResponseDelay>
      </times>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
    </data_reader>
    <!-- The newest sample only: the platform's servo loop wants the latest command. -->
    <data_reader profile_name="stream_latest">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
    </data_reader>

    <!-- The same streams best effort (the default, streams: best-effort): the real-time
         path, lowest latency and CPU. A lost sample is stepped over by the washout's dt guard;
         the platform wants only the newest command anyway. -->
    <data_writer profile_name="stream_be">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
    </data_writer>
    <data_reader profile_name="stream_be">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>64</depth></historyQos></topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
    </data_reader>
    <data_reader profile_name="stream_latest_be">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
    </data_reader>

    <!-- State a late joiner needs: both sides must ask for reliable and transient local. No
         data sharing here either: a writer would wait on the lock of a reader killed holding it
         (a console, a recorder), and a killed process leaves its segments in /dev/shm. -->
    <data_writer profile_name="state">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
    </data_writer>
    <data_reader profile_name="state">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
    </data_reader>

    <!-- Commands: reliable, every one kept until taken; each carries an id for its ack. -->
    <data_writer profile_name="command">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>16</depth></historyQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
    </data_writer>
    <data_reader profile_name="command">
      <topic><historyQos><kind>KEEP_LAST</kind><depth>16</depth></historyQos></topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
    </data_reader>
  </profiles>
</dds>
