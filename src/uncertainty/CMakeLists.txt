find_package(TBB REQUIRED)
find_package(Boost 1.74 REQUIRED)
lvstab_add_module(NAME uncertainty DEPS lvstab::core lvstab::model lvstab::pogo
                  PRIVATE_DEPS yaml-cpp fmt::fmt TBB::tbb Boost::headers)
