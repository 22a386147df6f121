<?xml version="1.0" encoding="UTF-8"?>
<!--
  Template: a Fast DDS participant that joins a secured cosim run (docs/security.md).
  Replace PKI with the absolute path of the folder made by deploy/security/make-pki.sh and
  NAME with the participant's identity in it (its scenario name: motor, terrain, ...; make
  one for a new name with `make-pki.sh PKI NAME:ROLE`). Load it together with
  configs/qos/cosim.xml (FASTRTPS_DEFAULT_PROFILES_FILE takes one file: copy this
  <participant> element into your copy of cosim.xml, or load both with
  DomainParticipantFactory::load_XML_profiles_file), then create the participant from the
  default participant QoS or with create_participant_with_profile("cosim_secure_participant").
  The properties are exactly those common/src/security.cpp sets for the built-in services.
-->
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <participant profile_name="cosim_secure_participant" is_default_profile="true">
      <rtps>
        <name>NAME</name>
        <propertiesPolicy>
          <properties>
            <!-- Authentication: builtin.PKI-DH with the run's CA and this identity. -->
            <property><name>dds.sec.auth.plugin</name><value>builtin.PKI-DH</value></property>
            <property>
              <name>dds.sec.auth.builtin.PKI-DH.identity_ca</name>
              <value>file://PKI/ca.pem</value>
            </property>
            <property>
              <name>dds.sec.auth.builtin.PKI-DH.identity_certificate</name>
              <value>file://PKI/NAME/cert.pem</value>
            </property>
            <property>
              <name>dds.sec.auth.builtin.PKI-DH.private_key</name>
              <value>file://PKI/NAME/key.pem</value>
            </property>
            <!-- Access control: the signed governance and this identity's permissions. -->
            <property>
              <name>dds.sec.access.plugin</name>
              <value>builtin.Access-Permissions</value>
            </property>
            <property>
              <name>dds.sec.access.builtin.Access-Permissions.permissions_ca</name>
              <value>file://PKI/ca.pem</value>
            </property>
            <property>
              <name>dds.sec.access.builtin.Access-Permissions.governance</name>
              <value>file://PKI/governance.p7s</value>
            </property>
            <property>
              <name>dds.sec.access.builtin.Access-Permissions.permissions</name>
              <value>file://PKI/NAME/permissions.p7s</value>
            </property>
            <!-- Encryption of discovery, liveliness and data, as the governance asks. -->
            <property><name>dds.sec.crypto.plugin</name><value>builtin.AES-GCM-GMAC</value></property>
          </properties>
        </propertiesPolicy>
      </rtps>
    </participant>
  </profiles>
</dds>
