// A deliberately wrong include for Architecture.WrongIncludeIsCaught: common/ has no Fast DDS.
#include <fastdds/dds/domain/DomainParticipant.hpp>
