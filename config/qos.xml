<?xml version="1.0" encoding="UTF-8" ?>
<!--
  Fast DDS 2.9 QoS profiles of the uavinspect runtime (docs/topics.md explains each choice).
  This file is compiled into every runtime binary (agent, world simulator, launcher), so the
  loopback-only default holds even when the file is not found at run time; pass
  `--qos FILE` to load an edited copy instead, and `--profile NAME` to select a participant
  profile by name.

  Writer liveliness: AUTOMATIC, 1 s lease, asserted every 200 ms (a 400 ms lease declared live
  agents dead on a loaded 2-core machine). Fast DDS 2.9 does not report a writer's liveliness
  lost while another writer of the same kind and lease keeps asserting on the reader's side
  (Fast-DDS #4373, fixed in later releases; MANUAL_BY_TOPIC behaves the same here), so the world
  learns that an agent died or hung from uavinspect/heartbeat, written by the agent's control
  loop itself. Beyond 20 agents every process raises the writer and reader leases to 50 ms per
  agent and the participant lease to twice that (docs/topics.md, "Liveliness and leases").

  Readers' initialAcknackDelay is 10 ms, never 0: Fast DDS 2.9 repeats a reader's initial
  ACKNACK to a matched writer, doubling the interval each time, until that writer's first
  heartbeat arrives, and 0 doubled stays 0, so a reader whose first heartbeat was lost (a full
  UDP buffer) re-sent it without pause (docs/topics.md, "Initial acknowledgements").

  Participant profiles:
    uavinspect_loopback   (default) DDS traffic never leaves the host: no builtin transports,
                          shared memory plus UDPv4 whitelisted to 127.0.0.1, discovery by unicast
                          to initial peers on 127.0.0.1 (no multicast).
    uavinspect_loopback_udp  as uavinspect_loopback without shared memory: every sample crosses
                          127.0.0.1 by UDP, where a capture on lo sees it (docs/security.md
                          checks with it that --secure sends no plaintext).
    uavinspect_multihost  (opt-in, `- -profile uavinspect_multihost`) the builtin UDPv4 transport on
                          every interface with multicast discovery, for processes on several
                          hosts of one domain.
  Readers of the topics every agent writes (position, bitset, position_query, position_reply,
  agent, command) keep ALL samples up to a per-instance limit instead of the last few: a writer
  that claims another agent's key (a forged sender, which the reader drops when it takes it) can
  then delay that agent's samples but never push them out of the reader's cache before they are
  taken (docs/security.md). Honest runs take every sample at once (at most 2 per instance wait).
  Fast DDS needs max_samples >= max_instances * max_samples_per_instance.

  The runtime raises maxInitialPeersRange of the UDPv4 transport to at least N + 8 at start-up,
  so every participant of an N-UAV run on one host is probed.
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>uavinspect_shm</transport_id>
        <type>SHM</type>
      </transport_descriptor>
      <transport_descriptor>
        <transport_id>uavinspect_udp_loopback</transport_id>
        <type>UDPv4</type>
        <!-- 4 MiB socket buffers (the kernel caps them at net.core.rmem_max / wmem_max): with
             the default 208 KiB, the discovery of 50 agent processes overflowed the receive
             buffers (672 375 datagrams dropped in one start-up; docs/runtime.md). -->
        <sendBufferSize>4194304</sendBufferSize>
        <receiveBufferSize>4194304</receiveBufferSize>
        <interfaceWhiteList>
          <address>127.0.0.1</address>
        </interfaceWhiteList>
        <maxInitialPeersRange>32</maxInitialPeersRange>
      </transport_descriptor>
      <transport_descriptor>
        <transport_id>uavinspect_udp_any</transport_id>
        <type>UDPv4</type>
      </transport_descriptor>
    </transport_descriptors>

    <participant profile_name="uavinspect_loopback" is_default_profile="true">
      <rtps>
        <name>uavinspect</name>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>uavinspect_shm</transport_id>
          <transport_id>uavinspect_udp_loopback</transport_id>
        </userTransports>
        <builtin>
          <discovery_config>
            <!-- A participant killed with SIGKILL is removed after at most 3 s, which unmatches
                 its readers, so reliable writers stop waiting for their acknowledgements. Shorter
                 leases (1 s) lost live participants on a 2-core machine under load. -->
            <leaseDuration><sec>3</sec><nanosec>0</nanosec></leaseDuration>
            <leaseAnnouncement><sec>0</sec><nanosec>500000000</nanosec></leaseAnnouncement>
          </discovery_config>
          <metatrafficUnicastLocatorList>
            <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
          </metatrafficUnicastLocatorList>
          <initialPeersList>
            <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
          </initialPeersList>
        </builtin>
      </rtps>
    </participant>

    <participant profile_name="uavinspect_loopback_udp">
      <rtps>
        <name>uavinspect</name>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>uavinspect_udp_loopback</transport_id>
        </userTransports>
        <builtin>
          <discovery_config>
            <leaseDuration><sec>3</sec><nanosec>0</nanosec></leaseDuration>
            <leaseAnnouncement><sec>0</sec><nanosec>500000000</nanosec></leaseAnnouncement>
          </discovery_config>
          <metatrafficUnicastLocatorList>
            <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
          </metatrafficUnicastLocatorList>
          <initialPeersList>
            <locator><udpv4><address>127.0.0.1</address></udpv4></locator>
          </initialPeersList>
        </builtin>
      </rtps>
    </participant>

    <!-- The multi-host profile without shared memory: every sample goes through the network
         stack, even between processes of one machine in different network namespaces (which
         share /dev/shm). scripts/netloss uses it so that nftables sees, and drops, all traffic. -->
    <participant profile_name="uavinspect_multihost_udp">
      <rtps>
        <name>uavinspect</name>
        <useBuiltinTransports>false</useBuiltinTransports>
        <userTransports>
          <transport_id>uavinspect_udp_any</transport_id>
        </userTransports>
        <builtin>
          <discovery_config>
            <leaseDuration><sec>2</sec><nanosec>0</nanosec></leaseDuration>
            <leaseAnnouncement><sec>0</sec><nanosec>500000000</nanosec></leaseAnnouncement>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>

    <participant profile_name="uavinspect_multihost">
      <rtps>
        <name>uavinspect</name>
        <builtin>
          <discovery_config>
            <leaseDuration><sec>2</sec><nanosec>0</nanosec></leaseDuration>
            <leaseAnnouncement><sec>0</sec><nanosec>500000000</nanosec></leaseAnnouncement>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>

    <!-- uavinspect/state: world -> one agent (content filter uav = %0). In lock-step the world
         writes state k+1 only after every command of step k, so two samples per instance is
         enough; in real time the agent steps on the newest. -->
    <data_writer profile_name="uavinspect_state_writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>2</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>520</max_samples><max_instances>257</max_instances>
          <max_samples_per_instance>2</max_samples_per_instance><allocated_samples>16</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <liveliness>
          <kind>AUTOMATIC</kind>
          <lease_duration><sec>1</sec><nanosec>0</nanosec></lease_duration>
          <announcement_period><sec>0</sec><nanosec>200000000</nanosec></announcement_period>
        </liveliness>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <times>
        <heartbeatPeriod><sec>0</sec><nanosec>5000000</nanosec></heartbeatPeriod>
        <nackResponseDelay><sec>0</sec><nanosec>0</nanosec></nackResponseDelay>
      </times>
    </data_writer>
    <data_reader profile_name="uavinspect_state_reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>2</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>4</max_samples><max_instances>1</max_instances>
          <max_samples_per_instance>2</max_samples_per_instance><allocated_samples>2</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <liveliness>
          <kind>AUTOMATIC</kind>
          <lease_duration><sec>1</sec><nanosec>0</nanosec></lease_duration>
        </liveliness>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <times>
        <initialAcknackDelay><sec>0</sec><nanosec>10000000</nanosec></initialAcknackDelay>
        <heartbeatResponseDelay><sec>0</sec><nanosec>0</nanosec></heartbeatResponseDelay>
      </times>
    </data_reader>

    <!-- uavinspect/command: agent -> world. The agent's liveliness (1 s lease) is how the
         world learns that an agent died. -->
    <data_writer profile_name="uavinspect_command_writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>4</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>4</max_samples><max_instances>1</max_instances>
          <max_samples_per_instance>4</max_samples_per_instance><allocated_samples>4</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <liveliness>
          <kind>AUTOMATIC</kind>
          <lease_duration><sec>1</sec><nanosec>0</nanosec></lease_duration>
          <announcement_period><sec>0</sec><nanosec>200000000</nanosec></announcement_period>
        </liveliness>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <times>
        <heartbeatPeriod><sec>0</sec><nanosec>5000000</nanosec></heartbeatPeriod>
        <nackResponseDelay><sec>0</sec><nanosec>0</nanosec></nackResponseDelay>
      </times>
    </data_writer>
    <data_reader profile_name="uavinspect_command_reader">
      <topic>
        <historyQos><kind>KEEP_ALL</kind></historyQos>
        <resourceLimitsQos>
          <max_samples>4112</max_samples><max_instances>257</max_instances>
          <max_samples_per_instance>16</max_samples_per_instance><allocated_samples>64</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <liveliness>
          <kind>AUTOMATIC</kind>
          <lease_duration><sec>1</sec><nanosec>0</nanosec></lease_duration>
        </liveliness>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <times>
        <initialAcknackDelay><sec>0</sec><nanosec>10000000</nanosec></initialAcknackDelay>
        <heartbeatResponseDelay><sec>0</sec><nanosec>0</nanosec></heartbeatResponseDelay>
      </times>
    </data_reader>

    <!-- uavinspect/position: agent -> agents whose box filter contains the position.
         TRANSIENT_LOCAL so an agent that matches late still gets the announcement (step -1).
         Depth 4: a neighbour's step k+1 sample may arrive before this agent used step k. -->
    <data_writer profile_name="uavinspect_position_writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>4</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>4</max_samples><max_instances>1</max_instances>
          <max_samples_per_instance>4</max_samples_per_instance><allocated_samples>4</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <liveliness>
          <kind>AUTOMATIC</kind>
          <lease_duration><sec>1</sec><nanosec>0</nanosec></lease_duration>
          <announcement_period><sec>0</sec><nanosec>200000000</nanosec></announcement_period>
        </liveliness>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <times>
        <heartbeatPeriod><sec>0</sec><nanosec>10000000</nanosec></heartbeatPeriod>
        <nackResponseDelay><sec>0</sec><nanosec>0</nanosec></nackResponseDelay>
      </times>
    </data_writer>
    <data_reader profile_name="uavinspect_position_reader">
      <topic>
        <historyQos><kind>KEEP_ALL</kind></historyQos>
        <resourceLimitsQos>
          <max_samples>4112</max_samples><max_instances>257</max_instances>
          <max_samples_per_instance>16</max_samples_per_instance><allocated_samples>64</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <liveliness>
          <kind>AUTOMATIC</kind>
          <lease_duration><sec>1</sec><nanosec>0</nanosec></lease_duration>
        </liveliness>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <times>
        <initialAcknackDelay><sec>0</sec><nanosec>10000000</nanosec></initialAcknackDelay>
        <heartbeatResponseDelay><sec>0</sec><nanosec>0</nanosec></heartbeatResponseDelay>
      </times>
    </data_reader>

    <!-- uavinspect/bitset: agent -> one Voronoi neighbour per sample (static filter
         recipient = %0). Keyed by (sender, recipient). -->
    <data_writer profile_name="uavinspect_bitset_writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>2</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>520</max_samples><max_instances>257</max_instances>
          <max_samples_per_instance>2</max_samples_per_instance><allocated_samples>16</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <liveliness>
          <kind>AUTOMATIC</kind>
          <lease_duration><sec>1</sec><nanosec>0</nanosec></lease_duration>
          <announcement_period><sec>0</sec><nanosec>200000000</nanosec></announcement_period>
        </liveliness>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <times>
        <heartbeatPeriod><sec>0</sec><nanosec>10000000</nanosec></heartbeatPeriod>
        <nackResponseDelay><sec>0</sec><nanosec>0</nanosec></nackResponseDelay>
      </times>
    </data_writer>
    <data_reader profile_name="uavinspect_bitset_reader">
      <topic>
        <historyQos><kind>KEEP_ALL</kind></historyQos>
        <resourceLimitsQos>
          <max_samples>2056</max_samples><max_instances>257</max_instances>
          <max_samples_per_instance>8</max_samples_per_instance><allocated_samples>16</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <liveliness>
          <kind>AUTOMATIC</kind>
          <lease_duration><sec>1</sec><nanosec>0</nanosec></lease_duration>
        </liveliness>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <times>
        <initialAcknackDelay><sec>0</sec><nanosec>10000000</nanosec></initialAcknackDelay>
        <heartbeatResponseDelay><sec>0</sec><nanosec>0</nanosec></heartbeatResponseDelay>
      </times>
    </data_reader>

    <!-- uavinspect/position_query: agent -> every agent, lock-step only and rare (a request
         outside the box certainly in force at the position writers). Volatile: a query is about
         the current step only. -->
    <data_writer profile_name="uavinspect_position_query_writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>4</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>4</max_samples><max_instances>1</max_instances>
          <max_samples_per_instance>4</max_samples_per_instance><allocated_samples>4</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <liveliness>
          <kind>AUTOMATIC</kind>
          <lease_duration><sec>1</sec><nanosec>0</nanosec></lease_duration>
          <announcement_period><sec>0</sec><nanosec>200000000</nanosec></announcement_period>
        </liveliness>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <times>
        <heartbeatPeriod><sec>0</sec><nanosec>100000000</nanosec></heartbeatPeriod>
        <nackResponseDelay><sec>0</sec><nanosec>0</nanosec></nackResponseDelay>
      </times>
    </data_writer>
    <data_reader profile_name="uavinspect_position_query_reader">
      <topic>
        <historyQos><kind>KEEP_ALL</kind></historyQos>
        <resourceLimitsQos>
          <max_samples>4112</max_samples><max_instances>257</max_instances>
          <max_samples_per_instance>16</max_samples_per_instance><allocated_samples>16</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <liveliness>
          <kind>AUTOMATIC</kind>
          <lease_duration><sec>1</sec><nanosec>0</nanosec></lease_duration>
        </liveliness>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <times>
        <initialAcknackDelay><sec>0</sec><nanosec>10000000</nanosec></initialAcknackDelay>
        <heartbeatResponseDelay><sec>0</sec><nanosec>0</nanosec></heartbeatResponseDelay>
      </times>
    </data_reader>

    <!-- uavinspect/position_reply: agent -> the requester only (static filter recipient = %0).
         Keyed by (sender, recipient). -->
    <data_writer profile_name="uavinspect_position_reply_writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>2</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>520</max_samples><max_instances>257</max_instances>
          <max_samples_per_instance>2</max_samples_per_instance><allocated_samples>16</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <liveliness>
          <kind>AUTOMATIC</kind>
          <lease_duration><sec>1</sec><nanosec>0</nanosec></lease_duration>
          <announcement_period><sec>0</sec><nanosec>200000000</nanosec></announcement_period>
        </liveliness>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <times>
        <heartbeatPeriod><sec>0</sec><nanosec>100000000</nanosec></heartbeatPeriod>
        <nackResponseDelay><sec>0</sec><nanosec>0</nanosec></nackResponseDelay>
      </times>
    </data_writer>
    <data_reader profile_name="uavinspect_position_reply_reader">
      <topic>
        <historyQos><kind>KEEP_ALL</kind></historyQos>
        <resourceLimitsQos>
          <max_samples>4112</max_samples><max_instances>257</max_instances>
          <max_samples_per_instance>16</max_samples_per_instance><allocated_samples>16</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <liveliness>
          <kind>AUTOMATIC</kind>
          <lease_duration><sec>1</sec><nanosec>0</nanosec></lease_duration>
        </liveliness>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <times>
        <initialAcknackDelay><sec>0</sec><nanosec>10000000</nanosec></initialAcknackDelay>
        <heartbeatResponseDelay><sec>0</sec><nanosec>0</nanosec></heartbeatResponseDelay>
      </times>
    </data_reader>

    <!-- uavinspect/heartbeat: agent -> world, every 50 ms from the agent's control loop.
         Best effort: a repair would only delay it, and one sample is one datagram, so the
         gaps in its seq measure the datagram loss from each agent to the world (runtime.json
         heartbeat_links). The writer keeps the last 1; the reader keeps 16 per agent (0.8 s):
         with 1, a world whose loop was slow to take them counted overwritten ones as lost
         (29.4 % read for 20 % injected under ThreadSanitizer, 0.2-0.6 % on a loss-free
         loopback). A hung agent is one silent for 1 s: 20 heartbeats in a row lost, 1e-8 at
         40 % loss. -->
    <data_writer profile_name="uavinspect_heartbeat_writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
    </data_writer>
    <data_reader profile_name="uavinspect_heartbeat_reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>16</depth></historyQos>
        <resourceLimitsQos>
          <max_samples>4112</max_samples><max_instances>257</max_instances>
          <max_samples_per_instance>16</max_samples_per_instance><allocated_samples>64</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
    </data_reader>

    <!-- uavinspect/agent: hello and readiness; TRANSIENT_LOCAL so a late agent sees who is
         already alive. -->
    <data_writer profile_name="uavinspect_agent_status_writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <liveliness>
          <kind>AUTOMATIC</kind>
          <lease_duration><sec>1</sec><nanosec>0</nanosec></lease_duration>
          <announcement_period><sec>0</sec><nanosec>200000000</nanosec></announcement_period>
        </liveliness>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <!-- Fast DDS's default heartbeat is 3 s: a lost final status was repaired too late for
           the world's 5 s flush under 40 % loss (scripts/netloss). -->
      <times>
        <heartbeatPeriod><sec>0</sec><nanosec>50000000</nanosec></heartbeatPeriod>
        <nackResponseDelay><sec>0</sec><nanosec>0</nanosec></nackResponseDelay>
      </times>
    </data_writer>
    <!-- Depth 8 per instance: a second agent with a live id writes to the same instance, and
         the first one's hello must stay visible next to it. -->
    <data_reader profile_name="uavinspect_agent_status_reader">
      <topic>
        <historyQos><kind>KEEP_ALL</kind></historyQos>
        <resourceLimitsQos>
          <max_samples>2400</max_samples><max_instances>300</max_instances>
          <max_samples_per_instance>8</max_samples_per_instance><allocated_samples>16</allocated_samples>
        </resourceLimitsQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <liveliness>
          <kind>AUTOMATIC</kind>
          <lease_duration><sec>1</sec><nanosec>0</nanosec></lease_duration>
        </liveliness>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
    </data_reader>

    <!-- uavinspect/status: world -> launcher and observers; the latest one for late joiners. -->
    <data_writer profile_name="uavinspect_mission_status_writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <liveliness>
          <kind>AUTOMATIC</kind>
          <lease_duration><sec>1</sec><nanosec>0</nanosec></lease_duration>
          <announcement_period><sec>0</sec><nanosec>200000000</nanosec></announcement_period>
        </liveliness>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
      <!-- Fast DDS's default heartbeat is 3 s: a lost final status was repaired too late for
           the world's 5 s flush under 40 % loss (scripts/netloss). -->
      <times>
        <heartbeatPeriod><sec>0</sec><nanosec>50000000</nanosec></heartbeatPeriod>
        <nackResponseDelay><sec>0</sec><nanosec>0</nanosec></nackResponseDelay>
      </times>
    </data_writer>
    <data_reader profile_name="uavinspect_mission_status_reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>TRANSIENT_LOCAL</kind></durability>
        <liveliness>
          <kind>AUTOMATIC</kind>
          <lease_duration><sec>1</sec><nanosec>0</nanosec></lease_duration>
        </liveliness>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
    </data_reader>

    <!-- uavinspect/clock: world -> observers; only the newest value matters. -->
    <data_writer profile_name="uavinspect_clock_writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
    </data_writer>
    <data_reader profile_name="uavinspect_clock_reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>1</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>BEST_EFFORT</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
    </data_reader>

    <!-- uavinspect/truth: world -> observers (the launcher's live view). Reliable so that a
         reader that keeps up misses no first inspection, keep-last so that the world never
         blocks on a slow or absent reader (the oldest sample goes), volatile: the launcher
         subscribes before the world starts. The world writes it once per period, without
         retry, and never waits for an acknowledgement. -->
    <data_writer profile_name="uavinspect_truth_writer">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>32</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
    </data_writer>
    <data_reader profile_name="uavinspect_truth_reader">
      <topic>
        <historyQos><kind>KEEP_LAST</kind><depth>64</depth></historyQos>
      </topic>
      <qos>
        <reliability><kind>RELIABLE</kind></reliability>
        <durability><kind>VOLATILE</kind></durability>
        <data_sharing><kind>OFF</kind></data_sharing>
      </qos>
    </data_reader>
  </profiles>
</dds>
