<?xml version="1.0" encoding="UTF-8"?>
<!-- swarmtwin's Fast DDS profile with DDS Security: the transports of fastdds-loopback.xml
     (shared memory and UDPv4 on 127.0.0.1 only, unicast discovery, no multicast). swarmtwin's
     programs load it instead of fastdds-loopback.xml when they are given a mission PKI
     (`--security DIR` or SWARMTWIN_SECURITY_DIR), and add the security properties themselves
     from the PKI's files (services/dds/security.cpp), so one profile serves every identity.
     Another Fast DDS application joins a secure mission with this same profile plus these
     properties in its <participant><rtps> (DIR is the PKI of scripts/make-pki, NAME its identity):
       <propertiesPolicy><properties>
         <property><name>dds.sec.auth.plugin</name><value>builtin.PKI-DH</value></property>
         <property><name>dds.sec.auth.builtin.PKI-DH.identity_ca</name><value>file://DIR/identity_ca.pem</value></property>
         <property><name>dds.sec.auth.builtin.PKI-DH.identity_certificate</name><value>file://DIR/NAME/cert.pem</value></property>
         <property><name>dds.sec.auth.builtin.PKI-DH.private_key</name><value>file://DIR/NAME/key.pem</value></property>
         <property><name>dds.sec.access.plugin</name><value>builtin.Access-Permissions</value></property>
         <property><name>dds.sec.access.builtin.Access-Permissions.permissions_ca</name><value>file://DIR/permissions_ca.pem</value></property>
         <property><name>dds.sec.access.builtin.Access-Permissions.governance</name><value>file://DIR/governance.p7s</value></property>
         <property><name>dds.sec.access.builtin.Access-Permissions.permissions</name><value>file://DIR/NAME/permissions.p7s</value></property>
         <property><name>dds.sec.crypto.plugin</name><value>builtin.AES-GCM-GMAC</value></property>
       </properties></propertiesPolicy>
     Fast DDS 2.9.1 has no secure Discovery Server: secure missions use simple discovery with
     unicast peers, as here. -->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>swarmtwin_secure_udp_loopback</transport_id>
        <type>UDPv4</type>
        <interfaceWhiteList>
          <address>127.0.0.1</address>
        </interfaceWhiteList>
        <!-- Large socket buffers: reliable bursts of sample batches otherwise overflow the receiver. -->
        <sendBufferSize>4194304</sendBufferSize>
        <receiveBufferSize>4194304</receiveBufferSize>
        <!-- Unicast discovery probes this many participant slots per peer address. -->
        <maxInitialPeersRange>32</maxInitialPeersRange>
      </transport_descriptor>
      <transport_descriptor>
        <transport_id>swarmtwin_secure_shm</transport_id>
        <type>SHM</type>
        <segment_size>8388608</segment_size>
        <port_queue_capacity>2048</port_queue_capacity>
      </transport_descriptor>
    </transport_descriptors>

    <participant profile_name="swarmtwin_secure_participant">
      <rtps>
        <userTransports>
          <transport_id>swarmtwin_secure_shm</transport_id>
          <transport_id>swarmtwin_secure_udp_loopback</transport_id>
        </userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <builtin>
          <metatrafficUnicastLocatorList>
            <locator>
              <udpv4>
                <address>127.0.0.1</address>
              </udpv4>
            </locator>
          </metatrafficUnicastLocatorList>
          <initialPeersList>
            <locator>
              <udpv4>
                <address>127.0.0.1</address>
              </udpv4>
            </locator>
          </initialPeersList>
          <discovery_config>
            <leaseDuration>
              <sec>10</sec>
            </leaseDuration>
            <leaseAnnouncement>
              <sec>2</sec>
            </leaseAnnouncement>
          </discovery_config>
        </builtin>
        <!-- No defaultUnicastLocatorList: user data then gets a locator of each transport, so
             participants on this host exchange data over shared memory, and the UDP locator (on
             127.0.0.1 only, by the whitelist) serves vendors without Fast DDS's SHM. -->
      </rtps>
    </participant>
  </profiles>
</dds>
