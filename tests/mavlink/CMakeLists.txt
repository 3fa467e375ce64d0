# act::mavlink tests (the codec links nothing but the standard library; act_add_test adds act::core).
act_add_test(NAME test_mavlink_codec SOURCES test_mavlink_codec.cpp LIBS act::mavlink)
act_add_test(NAME test_mavlink_roundtrip SOURCES test_mavlink_roundtrip.cpp LIBS act::mavlink)
act_add_test(NAME test_mavlink_fuzz SOURCES test_mavlink_fuzz.cpp LIBS act::mavlink)
