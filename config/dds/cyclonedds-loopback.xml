<?xml version="1.0" encoding="UTF-8"?>
<!-- swarmtwin's default Cyclone DDS profile, the counterpart of fastdds-loopback.xml: UDPv4 on the
     loopback interface only, unicast discovery to 127.0.0.1, no multicast, no shared memory. Nothing
     of this project leaves the host unless a user picks another profile on purpose.
     The domain id is not set here ("any"): swarmtwin-cyclone passes SWARMTWIN_DOMAIN_ID (default 0) to
     dds_create_participant, like the project's Fast DDS participants do. -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain id="any">
    <General>
      <Interfaces>
        <NetworkInterface name="lo"/>
      </Interfaces>
      <AllowMulticast>false</AllowMulticast>
      <!-- Fast DDS's UDP transport sends datagrams up to 65500 bytes; match it so that Cyclone does not
           cut a QueryReply (up to ~75 kB) into 14720-byte messages of 1344-byte fragments. -->
      <MaxMessageSize>65500B</MaxMessageSize>
    </General>
    <Discovery>
      <!-- One participant index per process, the lowest free one. The Fast DDS profile probes 32
           participant slots per peer address (maxInitialPeersRange 32, ids 0..31); probing 0..63 here
           covers all of those and leaves room for more Cyclone processes than slots. Each probe is one
           SPDP datagram per announcement period on loopback: cheap. -->
      <ParticipantIndex>auto</ParticipantIndex>
      <MaxAutoParticipantIndex>63</MaxAutoParticipantIndex>
      <Peers>
        <Peer address="127.0.0.1"/>
      </Peers>
      <!-- Announce this participant every 2 s, as the Fast DDS profile does (leaseAnnouncement 2 s). -->
      <SPDPInterval>2s</SPDPInterval>
    </Discovery>
    <Internal>
      <!-- 4 MiB, as the Fast DDS profile: reliable bursts of sample batches overflow smaller buffers.
           "min" stays at the system default so that a host with a lower rmem_max still starts. -->
      <SocketReceiveBufferSize min="default" max="4MiB"/>
      <SocketSendBufferSize min="default" max="4MiB"/>
      <!-- A writer blocks (up to the 100 ms max_blocking_time of RELIABLE) once more than WhcHigh
           bytes are unacknowledged; the adaptive default starts at 30 kB, below one full QueryReply
           (~80 kB), and a write of the next sample then times out before the reader's ack comes
           back. 1 MiB to start, 4 MiB at most: the socket buffers hold that much. -->
      <Watermarks>
        <WhcHighInit>1MiB</WhcHighInit>
        <WhcHigh>4MiB</WhcHigh>
      </Watermarks>
    </Internal>
    <!-- Off: Cyclone's shared memory (iceoryx) does not interoperate with Fast DDS's own SHM transport,
         so Fast DDS peers are reached over UDP on loopback anyway. -->
    <SharedMemory>
      <Enable>false</Enable>
    </SharedMemory>
    <Tracing>
      <Verbosity>warning</Verbosity>
      <OutputFile>stderr</OutputFile>
    </Tracing>
  </Domain>
</CycloneDDS>
