<?xml version="1.0" encoding="UTF-8"?>
<!-- swarmtwin's Cyclone DDS security section, used together with cyclonedds-loopback.xml:
       CYCLONEDDS_URI="file://config/dds/cyclonedds-loopback.xml,file://config/dds/cyclonedds-secure.xml"
     with SWARMTWIN_SECURITY_DIR set to a mission PKI of scripts/make-pki and
     SWARMTWIN_SECURITY_IDENTITY to one of its participants (Cyclone expands ${...} from the
     environment). The libraries are Debian's libdds_security_{auth,ac,crypto}.so.
     Secure Cyclone DDS 0.10.2 <-> Fast DDS 2.9.1 authenticates only when Cyclone begins the
     handshake, which the two certificates' subject names decide (SECURITY.md,
     tests/security/cyclone_secure_test.cpp). -->
<CycloneDDS xmlns="https://cdds.io/config">
  <Domain id="any">
    <Security>
      <Authentication>
        <Library path="dds_security_auth" initFunction="init_authentication" finalizeFunction="finalize_authentication"/>
        <IdentityCA>file:${SWARMTWIN_SECURITY_DIR}/identity_ca.pem</IdentityCA>
        <IdentityCertificate>file:${SWARMTWIN_SECURITY_DIR}/${SWARMTWIN_SECURITY_IDENTITY}/cert.pem</IdentityCertificate>
        <PrivateKey>file:${SWARMTWIN_SECURITY_DIR}/${SWARMTWIN_SECURITY_IDENTITY}/key.pem</PrivateKey>
      </Authentication>
      <AccessControl>
        <Library path="dds_security_ac" initFunction="init_access_control" finalizeFunction="finalize_access_control"/>
        <PermissionsCA>file:${SWARMTWIN_SECURITY_DIR}/permissions_ca.pem</PermissionsCA>
        <Governance>file:${SWARMTWIN_SECURITY_DIR}/governance.p7s</Governance>
        <Permissions>file:${SWARMTWIN_SECURITY_DIR}/${SWARMTWIN_SECURITY_IDENTITY}/permissions.p7s</Permissions>
      </AccessControl>
      <Cryptographic>
        <Library path="dds_security_crypto" initFunction="init_crypto" finalizeFunction="finalize_crypto"/>
      </Cryptographic>
    </Security>
  </Domain>
</CycloneDDS>
