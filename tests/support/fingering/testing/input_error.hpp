#pragma once
// The one way tests check bad input: the statement must throw fingering::InputError with exactly
// this message (the message is the user's only guide, so its text is part of the contract, as
// fmt's tests do with EXPECT_SYSTEM_ERROR). On a mismatch the failure shows both texts.
//
// **Example**:
//   EXPECT_INPUT_ERROR(theory::yield_stress(-1.0), "pressure: expected > 0 Pa, got -1");
#include <gtest/gtest.h>

#include <exception>
#include <string>

#include "fingering/core/error.hpp"

#define EXPECT_INPUT_ERROR(statement, expected_message)                                        \
  do {                                                                                         \
    try {                                                                                      \
      statement;                                                                               \
      ADD_FAILURE() << "expected InputError \"" << (expected_message)                          \
                    << "\", nothing thrown by: " #statement;                                   \
    } catch (const ::fingering::InputError& fingering_input_error_) {                          \
      EXPECT_EQ(std::string(fingering_input_error_.what()), std::string(expected_message))     \
          << "from: " #statement;                                                              \
    } catch (const std::exception& fingering_other_error_) {                                   \
      ADD_FAILURE() << "expected InputError \"" << (expected_message) << "\", got another "    \
                    << "exception: " << fingering_other_error_.what() << " from: " #statement; \
    }                                                                                          \
  } while (false)
